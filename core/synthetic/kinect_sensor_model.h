#pragma once
// What a Kinect v1 makes of a true depth image: projector shadows beside
// depth edges, ragged silhouette edges, random dropouts, disparity noise and
// 1/8-pixel disparity quantisation, range limits; depth in millimetres, 0 =
// no reading. Deterministic: the same true depth and frame seed give the
// same output bit for bit.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera/intrinsics.h"
#include "core/synthetic/synthetic_params.h"

namespace opensf {

// The structured-light geometry (Kinect v1): disparity d = f b / z, measured
// in 1/8 px at the sensor's native 640-wide resolution.
inline constexpr double kKinectDisparityFocalPx = 580.0;
inline constexpr double kKinectBaseline = 0.075;  // m, projector to the IR camera's right
inline constexpr double kKinectDisparityStepPx = 1.0 / 8.0;

// The depth step the quantisation leaves at distance z (metres).
double kinectDepthStep(double z);

// A small counter-based generator (splitmix64): cheap, and a frame's stream
// depends only on its seed, which is what makes seek(i) reproduce frame i.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

// The seed of frame `index` of a source seeded with `seed`.
std::uint64_t frameSeed(std::uint64_t seed, std::int64_t index);

class KinectSensorModel {
 public:
  KinectSensorModel(const CameraIntrinsics& camera, const SyntheticParams& params);
  // true_depth: camera z in metres (> 0 everywhere). out: mm, CV_16UC1.
  void apply(const cv::Mat1f& true_depth, std::uint64_t frame_seed, cv::Mat1w& out);

 private:
  void markShadows(const cv::Mat1f& depth);
  void roughenEdges(SplitMix64& rng);

  CameraIntrinsics camera_;
  SyntheticParams params_;
  cv::Mat1f depth_;  // working copy; 0 = no reading
  cv::Mat1f edge_source_;
  std::vector<std::uint16_t> depth_of_level_mm_;  // by disparity in 1/8 px
};

}  // namespace opensf
