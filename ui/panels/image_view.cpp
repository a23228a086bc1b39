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

// Integer arithmetic in plain loops the compiler vectorises: these run on
// every new frame for several panels, on the UI thread.
cv::Mat4b greyDepth(const cv::Mat1w& depth_mm, float near_m, float far_m) {
  cv::Mat4b out(depth_mm.size());
  const int near_mm = static_cast<int>(near_m * 1000.0f);
  const int span = std::max(1, static_cast<int>(far_m * 1000.0f) - near_mm);
  const std::int64_t scale = (std::int64_t{170} << 16) / span;  // grey 220 (near) down to 50 (far)
  for (int v = 0; v < depth_mm.rows; ++v) {
    const auto* d = depth_mm.ptr<std::uint16_t>(v);
    auto* o = out.ptr<std::uint8_t>(v);
    for (int u = 0; u < depth_mm.cols; ++u) {
      const int t = std::clamp(static_cast<int>(d[u]) - near_mm, 0, span);
      const auto g = static_cast<std::uint8_t>(d[u] == 0 ? 0 : 220 - static_cast<int>((t * scale) >> 16));
      o[4 * u] = o[4 * u + 1] = o[4 * u + 2] = g;
      o[4 * u + 3] = 255;
    }
  }
  return out;
}

void depthRange(const cv::Mat1w& depth_mm, float& near_m, float& far_m) {
  near_m = 0.5f;
  far_m = 4.0f;
  int lo = 65536, hi = 0;
  for (int v = 0; v < depth_mm.rows; ++v) {
    const auto* d = depth_mm.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_mm.cols; ++u) {
      const int x = d[u];
      hi = std::max(hi, x);
      lo = std::min(lo, x == 0 ? 65536 : x);
    }
  }
  if (hi <= 0) return;
  near_m = static_cast<float>(lo) / 1000.0f;
  far_m = static_cast<float>(std::max(lo + 10, hi)) / 1000.0f;
}

void tint(cv::Mat4b& image, const cv::Mat1b& mask, cv::Vec3b color, float amount) {
  if (mask.empty() || mask.size() != image.size()) return;
  const int a = std::clamp(static_cast<int>(amount * 256.0f + 0.5f), 0, 256);
  const int mixed[3] = {color[0] * a, color[1] * a, color[2] * a};
  for (int v = 0; v < image.rows; ++v) {
    const auto* m = mask.ptr<std::uint8_t>(v);
    auto* o = image.ptr<std::uint8_t>(v);
    for (int u = 0; u < image.cols; ++u) {
      if (m[u] == 0) continue;
      for (int c = 0; c < 3; ++c) o[4 * u + c] = static_cast<std::uint8_t>((o[4 * u + c] * (256 - a) + mixed[c]) >> 8);
    }
  }
}

void tintByLabel(cv::Mat4b& image, const cv::Mat1b& labels, const std::array<bool, 256>& which, float amount) {
  if (labels.empty() || labels.size() != image.size()) return;
  const int a = std::clamp(static_cast<int>(amount * 256.0f + 0.5f), 0, 256);
  std::array<std::array<int, 3>, 256> mixed{};
  for (int id = 0; id < 256; ++id) {
    const cv::Vec3b c = idColor(id);
    mixed[id] = {c[0] * a, c[1] * a, c[2] * a};
  }
  for (int v = 0; v < image.rows; ++v) {
    const auto* l = labels.ptr<std::uint8_t>(v);
    auto* o = image.ptr<std::uint8_t>(v);
    for (int u = 0; u < image.cols; ++u) {
      if (!which[l[u]]) continue;
      for (int c = 0; c < 3; ++c) o[4 * u + c] = static_cast<std::uint8_t>((o[4 * u + c] * (256 - a) + mixed[l[u]][c]) >> 8);
    }
  }
}

const cv::Mat4b& FrameImages::greyDepthOf(const std::shared_ptr<const FrameResult>& result) {
  if (result != grey_of_) {
    float near_m = 0, far_m = 0;
    depthRange(result->depth, near_m, far_m);
    grey_ = greyDepth(result->depth, near_m, far_m);
    grey_of_ = result;
  }
  return grey_;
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
