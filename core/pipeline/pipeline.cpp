#include "core/pipeline/pipeline.h"

#include <chrono>

namespace opensf {
namespace {

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Pipeline::Pipeline(const ParamSet& params, const CameraIntrinsics& camera)
    : params_(params), camera_(camera) {}

void Pipeline::reset() {}

void Pipeline::process(const Frame& frame, FrameResult& result) {
  const auto start = std::chrono::steady_clock::now();
  result.index = frame.index;
  result.timestamp = frame.timestamp;
  result.intrinsics = camera_;
  result.depth = frame.depth;
  result.valid_pixels = cv::countNonZero(frame.depth);
  result.truth = frame.truth;
  result.times = {};
  result.times.total_ms = millisecondsSince(start);
}

}  // namespace opensf
