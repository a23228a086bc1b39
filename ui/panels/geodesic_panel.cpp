#include "ui/panels/geodesic_panel.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "core/pipeline/pixel_explanation.h"

namespace opensf::ui {

void GeodesicPanel::drawContents(UiContext& ctx) {
  if (ImGui::Checkbox("iso-patches", &show_patches_)) dirty_ = true;
  ImGui::SameLine();
  if (ImGui::Checkbox("islands", &show_islands_)) dirty_ = true;
  if (!ctx.result || ctx.result->depth.empty()) {
    ImGui::TextDisabled("No frame yet: open a source (Source window).");
    return;
  }
  const GeodesicMap& m = ctx.result->geodesic;
  if (!m.valid() || m.width <= 0) {
    ImGui::TextDisabled("No user on frame %lld: the map starts from the tracked user's centre.",
                        static_cast<long long>(ctx.result->index));
    return;
  }
  if (ctx.result != shown_ || dirty_) {
    rebuild(*ctx.result);
    shown_ = ctx.result;
    dirty_ = false;
  }
  view_.draw(ImGui::GetTextLineHeightWithSpacing());
  drawOverlay(*ctx.result);
  if (const auto p = view_.hovered()) {
    ImGui::TextUnformatted(explainGeodesicPixel(*ctx.result, *p).text.c_str());
  } else {
    ImGui::TextDisabled("%dx%d working grid (step %d), max %.2f m, %d body px, %d reached, %d on islands, %d patches",
                        m.width, m.height, m.step, m.max_distance, m.body_pixels, m.reached_pixels, m.island_pixels,
                        ctx.result->features.patch_count);
  }
}

void GeodesicPanel::rebuild(const FrameResult& r) {
  const GeodesicMap& m = r.geodesic;
  const cv::Mat1f distance = m.distance();
  cv::Mat1b scaled(distance.size(), 0);
  cv::Mat1b on_body(distance.size(), 0);
  const float max_d = std::max(1e-3f, m.max_distance);
  for (int y = 0; y < distance.rows; ++y)
    for (int x = 0; x < distance.cols; ++x) {
      const float d = distance(y, x);
      if (d < 0) continue;
      scaled(y, x) = static_cast<std::uint8_t>(std::clamp(d / max_d, 0.0f, 1.0f) * 255.0f);
      on_body(y, x) = 255;
    }
  cv::Mat3b bgr;
  cv::applyColorMap(scaled, bgr, cv::COLORMAP_TURBO);
  cv::Mat4b image(distance.size(), cv::Vec4b(20, 20, 24, 255));
  for (int y = 0; y < distance.rows; ++y)
    for (int x = 0; x < distance.cols; ++x)
      if (on_body(y, x)) {
        const cv::Vec3b c = bgr(y, x);
        image(y, x) = {c[2], c[1], c[0], 255};
      }
  if (show_islands_ && !m.islands.empty()) tint(image, m.islands, {255, 0, 255}, 0.7f);
  if (show_patches_)
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) {
        const int here = isoPatchAt(r.features, m, x, y);
        if (here < 0) continue;
        const bool edge = (x > 0 && isoPatchAt(r.features, m, x - 1, y) != here) ||
                          (y > 0 && isoPatchAt(r.features, m, x, y - 1) != here);
        if (edge) image(y, x) = {255, 255, 255, 255};
      }
  view_.upload(image);
}

void GeodesicPanel::drawOverlay(const FrameResult& r) const {
  const GeodesicMap& m = r.geodesic;
  ImDrawList* list = view_.beginOverlay();
  const float radius = std::max(3.0f, view_.pixelsPerImagePixel() * 1.5f);
  const ImVec2 s = view_.toScreen(static_cast<float>(m.source.x), static_cast<float>(m.source.y));
  list->AddLine(ImVec2(s.x - radius * 2, s.y), ImVec2(s.x + radius * 2, s.y), IM_COL32(255, 255, 255, 255), 2);
  list->AddLine(ImVec2(s.x, s.y - radius * 2), ImVec2(s.x, s.y + radius * 2), IM_COL32(255, 255, 255, 255), 2);
  for (std::size_t i = 0; i < r.features.points.size(); ++i) {
    const FeaturePoint& f = r.features.points[i];
    const ImVec2 at = view_.toScreen(static_cast<float>(f.working.x), static_cast<float>(f.working.y));
    list->AddCircleFilled(at, radius, IM_COL32(255, 255, 255, 255));
    list->AddCircle(at, radius + 1, IM_COL32(0, 0, 0, 255), 0, 1.5f);
    char label[32];
    std::snprintf(label, sizeof(label), "%.2f m", f.geodesic);
    list->AddText(ImVec2(at.x + radius + 2, at.y - 7), IM_COL32(255, 255, 255, 255), label);
  }
  view_.endOverlay();
}

}  // namespace opensf::ui
