#pragma once
// The pipeline's first four stages (segmentation, geodesic map, features,
// tracking) run one by one on the same frames, each stage's heap allocations
// counted apart (Pipeline::process has no per-stage hook). For `opensf bench`
// and the steady-state allocation test (plain and sanitizer builds alike);
// counts are zero where allocationCountingEnabled() is false.
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera/intrinsics.h"
#include "core/features/feature_detector.h"
#include "core/features/feature_tracker.h"
#include "core/features/geodesic_map.h"
#include "core/pipeline/param_set.h"
#include "core/segmentation/segmenter.h"

namespace opensf::cli {

class StageAllocations {
 public:
  StageAllocations(const ParamSet& params, const CameraIntrinsics& camera);

  // Allocations of segmentation, geodesic, features, tracking on this frame
  // (the camera scaled to the frame's size when it differs).
  std::array<std::uint64_t, 4> process(const cv::Mat1w& depth);
  const UserSegment& segment() const { return segment_; }

 private:
  CameraIntrinsics camera_;
  Segmenter segmenter_;
  GeodesicMapper geodesic_;
  FeatureDetector detector_;
  FeatureTracker tracker_;
  UserSegment segment_;
  GeodesicMap map_;
  FeatureSet features_;
  std::vector<Track> tracks_;
};

}  // namespace opensf::cli
