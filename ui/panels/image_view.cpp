#include "ui/panels/image_view.h"

#include <algorithm>

namespace opensf::ui {

void ImageView::upload(const cv::Mat4b& rgba) { texture_.uploadRgba(rgba); }

void ImageView::draw(float reserve_height) {
  hovered_.reset();
  if (empty()) return;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float w = static_cast<float>(texture_.width());
  const float h = static_cast<float>(texture_.height());
  scale_ = std::max(0.01f, std::min(avail.x / w, (avail.y - reserve_height) / h));
  size_ = ImVec2(w * scale_, h * scale_);
  min_ = ImGui::GetCursorScreenPos();
  ImGui::Image(toImTexture(texture_.id()), size_);
  if (ImGui::IsItemHovered()) {
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const int u = std::clamp(static_cast<int>((mouse.x - min_.x) / scale_), 0, texture_.width() - 1);
    const int v = std::clamp(static_cast<int>((mouse.y - min_.y) / scale_), 0, texture_.height() - 1);
    hovered_ = cv::Point(u, v);
  }
}

ImVec2 ImageView::toScreen(float u, float v) const {
  return ImVec2(min_.x + (u + 0.5f) * scale_, min_.y + (v + 0.5f) * scale_);
}

ImDrawList* ImageView::beginOverlay() const {
  ImDrawList* list = ImGui::GetWindowDrawList();
  list->PushClipRect(min_, ImVec2(min_.x + size_.x, min_.y + size_.y), true);
  return list;
}

void ImageView::endOverlay() const { ImGui::GetWindowDrawList()->PopClipRect(); }

cv::Mat4b greyDepth(const cv::Mat1w& depth_mm, float near_m, float far_m) {
  cv::Mat4b out(depth_mm.size());
  const float near_mm = near_m * 1000.0f;
  const float span = std::max(1.0f, far_m * 1000.0f - near_mm);
  for (int v = 0; v < depth_mm.rows; ++v) {
    const auto* d = depth_mm.ptr<std::uint16_t>(v);
    auto* o = out.ptr<cv::Vec4b>(v);
    for (int u = 0; u < depth_mm.cols; ++u) {
      if (d[u] == 0) {
        o[u] = {0, 0, 0, 255};
        continue;
      }
      const float t = std::clamp((static_cast<float>(d[u]) - near_mm) / span, 0.0f, 1.0f);
      const auto g = static_cast<std::uint8_t>(220.0f - 170.0f * t);
      o[u] = {g, g, g, 255};
    }
  }
  return out;
}

void depthRange(const cv::Mat1w& depth_mm, float& near_m, float& far_m) {
  near_m = 0.5f;
  far_m = 4.0f;
  if (depth_mm.empty()) return;
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth_mm, &lo, &hi, nullptr, nullptr, depth_mm > 0);
  if (hi <= 0) return;
  near_m = static_cast<float>(lo / 1000.0);
  far_m = static_cast<float>(std::max(lo + 10.0, hi) / 1000.0);
}

void tint(cv::Mat4b& image, const cv::Mat1b& mask, cv::Vec3b color, float amount) {
  if (mask.empty() || mask.size() != image.size()) return;
  for (int v = 0; v < image.rows; ++v) {
    const auto* m = mask.ptr<std::uint8_t>(v);
    auto* o = image.ptr<cv::Vec4b>(v);
    for (int u = 0; u < image.cols; ++u) {
      if (m[u] == 0) continue;
      for (int c = 0; c < 3; ++c)
        o[u][c] = static_cast<std::uint8_t>(o[u][c] * (1.0f - amount) + color[c] * amount);
    }
  }
}

cv::Vec3b idColor(int id) {
  static const cv::Vec3b kPalette[] = {{230, 25, 75},  {60, 180, 75},   {255, 225, 25}, {0, 130, 200},
                                       {245, 130, 48}, {145, 30, 180},  {70, 240, 240}, {240, 50, 230},
                                       {210, 245, 60}, {250, 190, 212}, {0, 128, 128},  {170, 110, 40}};
  constexpr int n = sizeof(kPalette) / sizeof(kPalette[0]);
  return kPalette[((id % n) + n) % n];
}

ImU32 toImColor(cv::Vec3b rgb, int alpha) { return IM_COL32(rgb[0], rgb[1], rgb[2], alpha); }

}  // namespace opensf::ui
