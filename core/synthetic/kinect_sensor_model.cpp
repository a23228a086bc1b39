#include "core/synthetic/kinect_sensor_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace opensf {
namespace {

// Two neighbouring readings further apart than this are a depth edge (the
// Kinect's correlation window straddles two surfaces there).
float edgeThreshold(float z) { return 0.04f + 0.02f * z; }

}  // namespace

double kinectDepthStep(double z) {
  return z * z * kKinectDisparityStepPx / (kKinectDisparityFocalPx * kKinectBaseline);
}

std::uint64_t frameSeed(std::uint64_t seed, std::int64_t index) {
  SplitMix64 mix(seed * 0x2545F4914F6CDD1Dull ^ static_cast<std::uint64_t>(index));
  mix.next();
  return mix.next();
}

KinectSensorModel::KinectSensorModel(const CameraIntrinsics& camera, const SyntheticParams& params)
    : camera_(camera), params_(params) {
  // Quantised disparity takes whole values of 1/8 px, so the depths it can
  // report form a short table; nearer than kNearestLevelZ there is nothing.
  constexpr double kNearestLevelZ = 0.05;
  const double units_per_inverse_m = kKinectDisparityFocalPx * kKinectBaseline / kKinectDisparityStepPx;
  depth_of_level_mm_.assign(static_cast<std::size_t>(units_per_inverse_m / kNearestLevelZ) + 1, 0);
  for (std::size_t level = 1; level < depth_of_level_mm_.size(); ++level) {
    const double z = units_per_inverse_m / static_cast<double>(level);
    if (z >= params.min_range && z <= params.max_range && z * 1000 < 65535)
      depth_of_level_mm_[level] = static_cast<std::uint16_t>(std::lround(z * 1000));
  }
}

void KinectSensorModel::markShadows(const cv::Mat1f& depth) {
  // The projector sits `b` to the camera's right (+x); a surface point at
  // pixel u and depth z appears at u - f b / z in the projector's image. Going
  // right to left along a row, a point whose projector coordinate is not left
  // of everything seen so far is hidden from the projector: no pattern, no
  // reading. This leaves the familiar band on the left of foreground objects.
  const float k = static_cast<float>(camera_.fx * kKinectBaseline);
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    float* out = depth_.ptr<float>(v);
    float nearest_left = std::numeric_limits<float>::infinity();
    for (int u = depth.cols - 1; u >= 0; --u) {
      const float projector_u = static_cast<float>(u) - k / z[u];
      if (projector_u >= nearest_left) out[u] = 0;
      else nearest_left = projector_u;
    }
  }
}

void KinectSensorModel::roughenEdges(SplitMix64& rng) {
  // A pixel on a depth edge (or next to a lost one) is, with probability
  // edge_noise, either lost or given a neighbour's depth, so silhouettes fray
  // by a pixel either way, as the Kinect's do.
  depth_.copyTo(edge_source_);
  const std::uint64_t threshold =
      static_cast<std::uint64_t>(std::clamp(params_.edge_noise, 0.0, 1.0) * 4294967295.0);
  const int rows = depth_.rows, cols = depth_.cols;
  for (int v = 0; v < rows; ++v) {
    const float* up = edge_source_.ptr<float>(std::max(v - 1, 0));
    const float* mid = edge_source_.ptr<float>(v);
    const float* down = edge_source_.ptr<float>(std::min(v + 1, rows - 1));
    float* out = depth_.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      const float z = mid[u];
      if (z == 0) continue;
      const float neighbours[4] = {mid[std::max(u - 1, 0)], mid[std::min(u + 1, cols - 1)], up[u], down[u]};
      const float limit = edgeThreshold(z);
      // Most pixels are not on an edge: decide that without branches first.
      const bool on_edge = (std::abs(neighbours[0] - z) > limit) | (std::abs(neighbours[1] - z) > limit) |
                           (std::abs(neighbours[2] - z) > limit) | (std::abs(neighbours[3] - z) > limit);
      if (!on_edge) continue;
      int differing = 0;
      float candidates[4];
      for (float n : neighbours)
        if (std::abs(n - z) > limit) candidates[differing++] = n;
      const std::uint64_t r = rng.next();
      if ((r & 0xFFFFFFFFull) >= threshold) continue;
      out[u] = (r >> 63) ? 0.0f : candidates[(r >> 32) % static_cast<unsigned>(differing)];
    }
  }
}

void KinectSensorModel::apply(const cv::Mat1f& true_depth, std::uint64_t frame_seed, cv::Mat1w& out) {
  true_depth.copyTo(depth_);
  if (params_.shadows) markShadows(true_depth);
  SplitMix64 edge_rng(frame_seed ^ 0xD1B54A32D192ED03ull);
  if (params_.edge_noise > 0) roughenEdges(edge_rng);

  out.create(true_depth.rows, true_depth.cols);
  SplitMix64 rng(frame_seed);
  const std::uint64_t dropout_threshold =
      static_cast<std::uint64_t>(std::clamp(params_.dropout_rate, 0.0, 1.0) * 4294967296.0);
  // Disparity in quantisation units (1/8 px): units = f b / (z step).
  const float units_per_inverse_m = static_cast<float>(kKinectDisparityFocalPx * kKinectBaseline / kKinectDisparityStepPx);
  const float noise_units = static_cast<float>(params_.noise / kKinectDisparityStepPx);
  const bool quantize = params_.quantization;
  const float min_z = static_cast<float>(params_.min_range);
  const float max_z = static_cast<float>(params_.max_range);
  for (int v = 0; v < depth_.rows; ++v) {
    const float* z_row = depth_.ptr<float>(v);
    std::uint16_t* out_row = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_.cols; ++u) {
      // One draw per pixel whatever happens to it keeps the stream aligned.
      const std::uint64_t r = rng.next();
      const float z = z_row[u];
      if (z <= 0 || (r & 0xFFFFFFFFull) < dropout_threshold) {
        out_row[u] = 0;
        continue;
      }
      float units = units_per_inverse_m / z;
      if (noise_units > 0) {
        // Sum of four uniforms (Irwin-Hall), scaled to unit variance: close
        // enough to Gaussian for sensor noise and much cheaper.
        const float sum = static_cast<float>(((r >> 32) & 0xFF) + ((r >> 40) & 0xFF) + ((r >> 48) & 0xFF) +
                                             ((r >> 56) & 0xFF) + 2) / 256.0f;
        units += noise_units * (sum - 2.0f) * 1.7320508f;
      }
      if (quantize) {
        // Whole units only; the table holds each level's depth in mm (0 out of range).
        const int level = static_cast<int>(units + 0.5f);
        out_row[u] = level > 0 && level < static_cast<int>(depth_of_level_mm_.size()) ? depth_of_level_mm_[level] : 0;
        continue;
      }
      const float measured = units > 0 ? units_per_inverse_m / units : 0.0f;
      out_row[u] = (measured < min_z || measured > max_z || measured <= 0)
                       ? std::uint16_t{0}
                       : static_cast<std::uint16_t>(std::min(measured * 1000.0f + 0.5f, 65535.0f));
    }
  }
}

}  // namespace opensf
