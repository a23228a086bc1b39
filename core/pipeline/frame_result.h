#pragma once
// Everything one frame produced, as a value: what the CLI writes, the tests
// check and the workbench panels draw. Stages fill their part; nobody reaches
// into a stage.
#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera/frame.h"
#include "core/camera/intrinsics.h"
#include "core/features/feature_detector.h"
#include "core/features/feature_tracker.h"
#include "core/features/geodesic_map.h"
#include "core/fitting/skeleton_result.h"
#include "core/segmentation/segmenter.h"

namespace opensf {

struct StageTimes {
  double segmentation_ms = 0;
  double geodesic_ms = 0;
  double features_ms = 0;
  double tracking_ms = 0;
  double fitting_ms = 0;
  double total_ms = 0;
};

struct FrameResult {
  std::int64_t index = 0;
  double timestamp = 0;
  CameraIntrinsics intrinsics;
  cv::Mat1w depth;            // the input, mm
  int valid_pixels = 0;       // depth readings in the frame
  std::optional<GroundTruth> truth;
  cv::Mat1w background;       // the background model's image, mm (empty for method none)
  UserSegment segment;        // foreground, user map, user mask, contours, point cloud
  GeodesicMap geodesic;       // distances, islands and paths on the working grid
  FeatureSet features;        // torso and the geodesic extrema
  std::vector<Track> tracks;  // every live track, measured or extrapolated, by id
  SkeletonResult skeleton;    // the fitted joints and the tracks' labels
  StageTimes times;

  // The buffers are reused frame to frame; a copy that must outlive the next
  // process() call (a UI snapshot) takes deepCopy().
  FrameResult deepCopy() const;
};

}  // namespace opensf
