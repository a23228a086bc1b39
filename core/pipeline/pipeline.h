#pragma once
// The tracker: Frame -> FrameResult through the stages, the same code in the
// CLI, tests, benchmark and workbench. Temporal state is explicit so a frame
// can be re-processed or the playback stepped back with identical results.
#include "core/camera/intrinsics.h"
#include "core/features/feature_detector.h"
#include "core/features/feature_tracker.h"
#include "core/features/geodesic_map.h"
#include "core/fitting/skeleton_fitter.h"
#include "core/segmentation/segmenter.h"
#include "core/pipeline/frame_result.h"
#include "core/pipeline/param_set.h"

namespace opensf {

// Everything temporal in the pipeline, as a value: restore it and the next
// frame comes out exactly as it did the first time.
struct PipelineState {
  SegmenterState segmenter;
  TrackerState tracker;
  FitterState fitter;
};

class Pipeline {
 public:
  Pipeline(const ParamSet& params, const CameraIntrinsics& camera);

  // Throws Error naming a parameter the stages cannot use (an unknown method).
  void setParams(const ParamSet& params);
  const ParamSet& params() const { return params_; }
  // Forgets all temporal state (background, tracks): as if freshly opened.
  void reset();
  void process(const Frame& frame, FrameResult& result);

  PipelineState saveState() const;
  void restoreState(const PipelineState& state);

 private:
  ParamSet params_;
  CameraIntrinsics camera_;
  Segmenter segmenter_;
  GeodesicMapper geodesic_;
  FeatureDetector detector_;
  FeatureTracker tracker_;
  SkeletonFitter fitter_;
};

}  // namespace opensf
