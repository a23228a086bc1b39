#include "ui/panels/depth_panel.h"

#include <algorithm>

#include "core/pipeline/pixel_explanation.h"
#include "ui/panels/skeleton_overlay.h"

namespace opensf::ui {

DepthPanel::DepthPanel() : Panel("Depth", true) {}

DepthPanel::~DepthPanel() {
  if (empty_vao_ != 0) glDeleteVertexArrays(1, &empty_vao_);
}

void DepthPanel::loadShaders(UiContext& ctx) {
  shaders_loaded_ = true;
  program_ = ShaderProgram::load(ctx.shader_dir, "fullscreen.vert", "depth.frag");
  if (!program_.valid()) ctx.status_line.show(program_.error(), true);
  glGenVertexArrays(1, &empty_vao_);  // core profile draws need a bound vertex array
}

void DepthPanel::drawContents(UiContext& ctx) {
  if (!shaders_loaded_) loadShaders(ctx);
  drawRangeControls();
  if (!program_.valid()) {
    ImGui::TextColored({1, 0.4f, 0.4f, 1}, "Depth view unavailable:");
    ImGui::TextWrapped("%s", program_.error().c_str());
    return;
  }
  if (!ctx.result || ctx.result->depth.empty()) {
    ImGui::TextDisabled("No frame yet: open a source (Source window).");
    return;
  }
  // The first frame of each source picks a range that shows it.
  if (ctx.status.source_name != source_name_) {
    source_name_ = ctx.status.source_name;
    fit_next_frame_ = true;
  }
  if (!shown_ || (fit_next_frame_ && ctx.result != shown_)) {
    fitRange(ctx.result->depth);
    fit_next_frame_ = false;
  }
  if (ctx.result != shown_ || dirty_) renderColormap(ctx.result);

  // Fit the image into the window, keeping its aspect ratio.
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float aspect = static_cast<float>(colored_.width()) / static_cast<float>(colored_.height());
  ImVec2 size(avail.x, avail.x / aspect);
  if (size.y > avail.y - ImGui::GetTextLineHeightWithSpacing()) {
    size.y = std::max(1.0f, avail.y - ImGui::GetTextLineHeightWithSpacing());
    size.x = size.y * aspect;
  }
  const ImVec2 image_min = ImGui::GetCursorScreenPos();
  // The framebuffer's row 0 is the bottom: flip v.
  ImGui::Image(toImTexture(colored_.colorTexture()), size, ImVec2(0, 1), ImVec2(1, 0));
  const bool hovered = ImGui::IsItemHovered();
  const cv::Size frame_size = ctx.result->depth.size();
  ImDrawList* list = ImGui::GetWindowDrawList();
  list->PushClipRect(image_min, ImVec2(image_min.x + size.x, image_min.y + size.y), true);
  drawSkeleton2D(list, ctx.result->skeleton, [&](cv::Point2f p) {
    return ImVec2(image_min.x + (p.x + 0.5f) / static_cast<float>(frame_size.width) * size.x,
                  image_min.y + (p.y + 0.5f) / static_cast<float>(frame_size.height) * size.y);
  });
  list->PopClipRect();
  if (hovered)
    drawHoverInfo(*ctx.result, image_min, size);
  else
    ImGui::TextDisabled("frame %lld, %d valid pixels; hover for depth and 3D point",
                            static_cast<long long>(ctx.result->index), ctx.result->valid_pixels);
}

void DepthPanel::drawRangeControls() {
  ImGui::SetNextItemWidth(std::min(260.0f, ImGui::GetContentRegionAvail().x * 0.6f));
  if (ImGui::DragFloatRange2("Range", &near_m_, &far_m_, 0.01f, 0.1f, 10.0f, "near %.2f m", "far %.2f m",
                             ImGuiSliderFlags_AlwaysClamp))
    dirty_ = true;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Depths mapped from red (near) to blue (far); drag to change.");
  ImGui::SameLine();
  if (ImGui::SmallButton("Fit range") && shown_) fitRange(shown_->depth);
}

void DepthPanel::fitRange(const cv::Mat1w& depth_mm) {
  if (depth_mm.empty()) return;
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth_mm, &lo, &hi, nullptr, nullptr, depth_mm > 0);
  if (hi <= 0) return;
  near_m_ = static_cast<float>(lo / 1000.0);
  far_m_ = static_cast<float>(std::max(lo + 10.0, hi) / 1000.0);
  dirty_ = true;
}

void DepthPanel::renderColormap(const std::shared_ptr<const FrameResult>& result) {
  depth_texture_.uploadDepth(result->depth);
  colored_.resize(result->depth.cols, result->depth.rows, false);
  colored_.bind();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  program_.use();
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, depth_texture_.id());
  program_.set("depth_mm", 0);
  program_.set("near_mm", near_m_ * 1000.0f);
  program_.set("far_mm", far_m_ * 1000.0f);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  const ImGuiIO& io = ImGui::GetIO();
  Framebuffer::unbind(static_cast<int>(io.DisplaySize.x * io.DisplayFramebufferScale.x),
                      static_cast<int>(io.DisplaySize.y * io.DisplayFramebufferScale.y));
  shown_ = result;
  dirty_ = false;
}

void DepthPanel::drawHoverInfo(const FrameResult& result, ImVec2 image_min, ImVec2 image_size) const {
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const int u = std::clamp(static_cast<int>((mouse.x - image_min.x) / image_size.x * result.depth.cols), 0,
                           result.depth.cols - 1);
  const int v = std::clamp(static_cast<int>((mouse.y - image_min.y) / image_size.y * result.depth.rows), 0,
                           result.depth.rows - 1);
  ImGui::TextUnformatted(explainDepthPixel(result, cv::Point(u, v)).text.c_str());
}

}  // namespace opensf::ui
