#pragma once
// The synthetic scene as a source: a room seen by a simulated Kinect v1, a
// person acting out a motion clip, optionally a second person at the back.
// Frame 0 is always the empty room (the first-frame background model needs
// it), whatever the clip says. Seekable and deterministic per frame index.
#include <memory>
#include <string>

#include "core/sources/source.h"
#include "core/synthetic/body_model.h"
#include "core/synthetic/depth_renderer.h"
#include "core/synthetic/kinect_sensor_model.h"
#include "core/synthetic/motion_clip.h"
#include "core/synthetic/synthetic_params.h"

namespace opensf {

class SyntheticSource final : public RecordedSource {
 public:
  // `name` is what the source was opened by ("synthetic:wave_right").
  SyntheticSource(MotionClip clip, const SyntheticParams& params, const std::string& name);

  const SourceInfo& info() const override { return info_; }
  bool read(Frame& frame) override;
  void seek(std::int64_t index) override;
  std::int64_t position() const override { return position_; }

  // Renders frame `index` without moving the position.
  void render(std::int64_t index, Frame& frame);
  const MotionClip& clip() const { return clip_; }
  const BodyDimensions& dimensions() const { return dimensions_; }
  // The first person's posed body at frame `index` (world frame).
  PosedBody bodyAt(std::int64_t index) const;
  const DepthRenderer& renderer() const { return renderer_; }

 private:
  MotionClip clip_;
  SyntheticParams params_;
  BodyDimensions dimensions_;
  BodyDimensions second_dimensions_;
  DepthRenderer renderer_;
  KinectSensorModel sensor_;
  SourceInfo info_;
  std::int64_t position_ = 0;
};

// "synthetic" (= synthetic:demo), "synthetic:CLIP" or "synthetic:/path/clip.json".
std::unique_ptr<SyntheticSource> openSyntheticSource(const std::string& name, const SyntheticParams& params);

// The camera a SyntheticSource with these parameters uses.
CameraIntrinsics syntheticCamera(const SyntheticParams& params);

}  // namespace opensf
