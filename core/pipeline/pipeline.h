#pragma once
// The tracker: Frame -> FrameResult through the stages, the same code in the
// CLI, tests, benchmark and workbench. Temporal state is explicit so a frame
// can be re-processed or the playback stepped back with identical results.
#include "core/camera/intrinsics.h"
#include "core/pipeline/frame_result.h"
#include "core/pipeline/param_set.h"

namespace opensf {

class Pipeline {
 public:
  Pipeline(const ParamSet& params, const CameraIntrinsics& camera);

  void setParams(const ParamSet& params) { params_ = params; }
  const ParamSet& params() const { return params_; }
  // Forgets all temporal state (background, tracks): as if freshly opened.
  void reset();
  void process(const Frame& frame, FrameResult& result);

 private:
  ParamSet params_;
  CameraIntrinsics camera_;
};

}  // namespace opensf
