#pragma once
// What the 2D panels (segmentation, geodesic, features, ground truth) share:
// an RGBA image built on the CPU from a FrameResult, shown fitted into the
// window with its aspect ratio, with overlays drawn in image pixels through
// toScreen() and the hovered image pixel. Plus the colourings they use.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include <imgui.h>
#include <opencv2/core.hpp>

#include "core/pipeline/frame_result.h"
#include "ui/gl/gl_objects.h"

namespace opensf::ui {

class ImageView {
 public:
  void upload(const cv::Mat4b& rgba);
  bool empty() const { return texture_.width() == 0; }
  // Draws the image into the space left in the window, keeping
  // `reserve_height` pixels below it; overlays drawn until the next draw()
  // are clipped to it.
  void draw(float reserve_height);
  // The screen position of image pixel (u, v)'s centre.
  ImVec2 toScreen(float u, float v) const;
  ImVec2 toScreen(cv::Point2f p) const { return toScreen(p.x, p.y); }
  float pixelsPerImagePixel() const { return scale_; }
  // The image pixel under the mouse, when the image is hovered.
  std::optional<cv::Point> hovered() const { return hovered_; }
  // Overlays: the window's draw list clipped to the image. Call
  // endOverlay() once done.
  ImDrawList* beginOverlay() const;
  void endOverlay() const;

 private:
  Texture2D texture_;
  ImVec2 min_{0, 0};
  ImVec2 size_{0, 0};
  float scale_ = 1;
  std::optional<cv::Point> hovered_;
};

// Depth in mm as grey, near bright; 0 (no reading) black.
cv::Mat4b greyDepth(const cv::Mat1w& depth_mm, float near_m, float far_m);
// The depth's own reading range, for greyDepth (defaults when empty).
void depthRange(const cv::Mat1w& depth_mm, float& near_m, float& far_m);
// Mixes `color` (RGB) into the pixels of `image` where mask != 0.
void tint(cv::Mat4b& image, const cv::Mat1b& mask, cv::Vec3b color, float amount);
// Mixes idColor(label) into the pixels whose label is marked in `which`
// (one pass for every user, no per-user mask).
void tintByLabel(cv::Mat4b& image, const cv::Mat1b& labels, const std::array<bool, 256>& which, float amount);

// The images several panels start from, made once per FrameResult on show
// (the Segmentation, Features and Ground truth views all begin with the
// depth in grey over its own range).
class FrameImages {
 public:
  const cv::Mat4b& greyDepthOf(const std::shared_ptr<const FrameResult>& result);

 private:
  std::shared_ptr<const FrameResult> grey_of_;
  cv::Mat4b grey_;
};
// A distinct colour for a small integer id (users, tracks).
cv::Vec3b idColor(int id);
ImU32 toImColor(cv::Vec3b rgb, int alpha = 255);

}  // namespace opensf::ui
