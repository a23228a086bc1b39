#pragma once
// Everything one frame produced, as a value: what the CLI writes, the tests
// check and the workbench panels draw. Stages fill their part; nobody reaches
// into a stage.
#include <cstdint>
#include <optional>

#include <opencv2/core.hpp>

#include "core/camera/frame.h"
#include "core/camera/intrinsics.h"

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
  StageTimes times;
};

}  // namespace opensf
