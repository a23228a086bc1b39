#pragma once
// The depth frame, colour-mapped on the GPU (shaders/depth.frag samples the
// R16 depth texture) into an offscreen texture ImGui shows. Hovering names
// the pixel, its depth and its 3D point.
#include <memory>
#include <string>

#include "ui/gl/gl_objects.h"
#include "ui/gl/shader_program.h"
#include "ui/panel.h"

namespace opensf::ui {

class DepthPanel final : public Panel {
 public:
  DepthPanel();
  ~DepthPanel() override;

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  void loadShaders(UiContext& ctx);
  void renderColormap(const std::shared_ptr<const FrameResult>& result);
  void drawRangeControls();
  void fitRange(const cv::Mat1w& depth_mm);
  void drawHoverInfo(const FrameResult& result, ImVec2 image_min, ImVec2 image_size) const;

  bool shaders_loaded_ = false;
  ShaderProgram program_;
  Texture2D depth_texture_;
  Framebuffer colored_;
  GLuint empty_vao_ = 0;
  std::shared_ptr<const FrameResult> shown_;  // what colored_ holds
  std::string source_name_;                   // the source the range was last fitted for
  bool fit_next_frame_ = false;
  float near_m_ = 0.5f;
  float far_m_ = 4.0f;
  bool dirty_ = true;
};

}  // namespace opensf::ui
