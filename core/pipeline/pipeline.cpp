#include "core/pipeline/pipeline.h"

#include <chrono>

namespace opensf {
namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

FrameResult FrameResult::deepCopy() const {
  FrameResult copy = *this;
  copy.depth = depth.clone();
  copy.background = background.clone();
  copy.segment.foreground = segment.foreground.clone();
  copy.segment.user_map = segment.user_map.clone();
  copy.segment.user_mask = segment.user_mask.clone();
  copy.geodesic.distance_padded = geodesic.distance_padded.clone();
  copy.geodesic.predecessor_padded = geodesic.predecessor_padded.clone();
  copy.geodesic.points_padded = geodesic.points_padded.clone();
  copy.geodesic.islands = geodesic.islands.clone();
  copy.features.patches = features.patches.clone();
  if (truth) copy.truth->person_mask = truth->person_mask.clone();
  return copy;
}

Pipeline::Pipeline(const ParamSet& params, const CameraIntrinsics& camera) : camera_(camera) {
  setParams(params);
}

void Pipeline::setParams(const ParamSet& params) {
  fitter_.setParams({params.fitting, params.classifiers});  // first: it throws on an unknown model
  params_ = params;
  segmenter_.setParams({params.background, params.segmentation});
  geodesic_.setParams({params.geodesic});
  detector_.setParams(params.features);
  tracker_.setParams(params.tracking);
}

void Pipeline::reset() {
  segmenter_.reset();
  tracker_.reset();
  fitter_.reset();
}

PipelineState Pipeline::saveState() const {
  return {segmenter_.saveState(), tracker_.saveState(), fitter_.saveState()};
}

void Pipeline::restoreState(const PipelineState& state) {
  segmenter_.restoreState(state.segmenter);
  tracker_.restoreState(state.tracker);
  fitter_.restoreState(state.fitter);
}

void Pipeline::process(const Frame& frame, FrameResult& result) {
  const auto start = Clock::now();
  result.index = frame.index;
  result.timestamp = frame.timestamp;
  result.intrinsics = camera_;
  result.depth = frame.depth;
  result.valid_pixels = frame.depth.empty() ? 0 : cv::countNonZero(frame.depth);
  result.truth = frame.truth;
  result.times = {};

  // A frame of another size than the camera was described with (a resized
  // recording): the same camera at that size.
  if (!frame.depth.empty() && (frame.depth.cols != camera_.width || frame.depth.rows != camera_.height))
    camera_ = camera_.scaled(frame.depth.cols, frame.depth.rows);
  result.intrinsics = camera_;

  auto t = Clock::now();
  segmenter_.process(frame.depth, camera_, result.segment);
  // The model's image itself, not a copy (614 KB a frame at 640x480): like
  // every buffer of the result it is valid until the next process() call, and
  // deepCopy() clones it for a snapshot.
  result.background = segmenter_.background();
  result.times.segmentation_ms = millisecondsSince(t);

  t = Clock::now();
  geodesic_.process(frame.depth, result.segment.user_mask, result.segment.user_box, result.segment.centroid, camera_,
                    result.geodesic);
  result.times.geodesic_ms = millisecondsSince(t);

  t = Clock::now();
  detector_.process(result.geodesic, result.features);
  result.times.features_ms = millisecondsSince(t);

  t = Clock::now();
  tracker_.process(result.features, camera_, result.tracks);
  result.times.tracking_ms = millisecondsSince(t);

  t = Clock::now();
  fitter_.process({frame.depth, result.segment, result.geodesic, result.features, result.tracks, camera_},
                  result.skeleton);
  result.times.fitting_ms = millisecondsSince(t);

  result.times.total_ms = millisecondsSince(start);
}

}  // namespace opensf
