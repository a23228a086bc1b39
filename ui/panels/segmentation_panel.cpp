#include "ui/panels/segmentation_panel.h"

#include <cmath>
#include <string>

#include "core/pipeline/pixel_explanation.h"

namespace opensf::ui {
namespace {

const cv::Vec3b kTracked{60, 220, 90};
const cv::Vec3b kForeground{70, 130, 255};
const cv::Vec3b kRemoved{240, 70, 60};

int thresholdMm(double threshold_m) { return static_cast<int>(std::lround(threshold_m * 1000.0)); }

// The segmenter's test, on the frame's own images: a reading that differs
// from the background by more than the threshold, or where the background
// has none. Recomputed here because the result keeps only the foreground
// after erosion and median.
cv::Mat1b thresholdAgainst(const cv::Mat1w& depth, const cv::Mat1w& background, double threshold_m) {
  cv::Mat1b out(depth.size(), 0);
  const bool have_background = !background.empty() && background.size() == depth.size();
  const int thr = thresholdMm(threshold_m);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const int d = depth(v, u);
      if (d == 0) continue;
      const int b = have_background ? background(v, u) : 0;
      if (b == 0 || std::abs(d - b) > thr) out(v, u) = 255;
    }
  return out;
}

}  // namespace

void SegmentationPanel::drawContents(UiContext& ctx) {
  const char* layers[] = {"Overview", "Background", "Threshold, then erode + median", "User map"};
  int layer = static_cast<int>(layer_);
  ImGui::SetNextItemWidth(220);
  if (ImGui::Combo("##layer", &layer, layers, IM_ARRAYSIZE(layers))) {
    layer_ = static_cast<Layer>(layer);
    dirty_ = true;
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Overview: tracked user green, other users by id, other foreground blue.\n"
                      "Threshold: white = kept after erosion and median, red = removed by them.");
  ImGui::SameLine();
  ImGui::Checkbox("contours", &show_contours_);
  if (!ctx.result || ctx.result->depth.empty()) {
    ImGui::TextDisabled("No frame yet: open a source (Source window).");
    return;
  }
  const double threshold = ctx.session.params().segmentation.threshold;
  if (ctx.result != shown_ || dirty_ || threshold != threshold_m_) {
    threshold_m_ = threshold;
    rebuild(ctx.result, ctx.images);
    shown_ = ctx.result;
    dirty_ = false;
  }
  view_.draw(ImGui::GetTextLineHeightWithSpacing() * 2);
  drawOverlay(*ctx.result);
  const UserSegment& s = ctx.result->segment;
  if (const auto p = view_.hovered())
    explainPixel(*ctx.result, *p);
  else
    ImGui::TextDisabled("%zu contours, %zu users, tracked user %d (%d px); hover a pixel: why is it in or out?",
                        s.contours.size(), s.users.size(), s.user_id, s.user_pixels);
}

void SegmentationPanel::rebuild(const std::shared_ptr<const FrameResult>& result, FrameImages& images) {
  const FrameResult& r = *result;
  const UserSegment& s = r.segment;
  std::array<bool, 256> other_users{};
  std::array<bool, 256> every_user{};
  for (const UserInfo& user : s.users) {
    other_users[static_cast<std::uint8_t>(user.id)] = user.id != s.user_id;
    every_user[static_cast<std::uint8_t>(user.id)] = true;
  }
  cv::Mat4b image;
  switch (layer_) {
    case Layer::Overview:
      images.greyDepthOf(result).copyTo(image);
      tint(image, s.foreground, kForeground, 0.45f);
      tintByLabel(image, s.user_map, other_users, 0.6f);
      tint(image, s.user_mask, kTracked, 0.6f);
      break;
    case Layer::Background: {
      float near_m = 0, far_m = 0;
      depthRange(r.depth, near_m, far_m);
      image = r.background.empty() ? cv::Mat4b(r.depth.size(), cv::Vec4b(0, 0, 0, 255))
                                   : greyDepth(r.background, near_m, far_m);
      break;
    }
    case Layer::Threshold:
      image = cv::Mat4b(r.depth.size(), cv::Vec4b(20, 20, 24, 255));
      tint(image, thresholdAgainst(r.depth, r.background, threshold_m_), kRemoved, 1.0f);
      tint(image, s.foreground, {235, 235, 235}, 1.0f);
      break;
    case Layer::UserMap:
      image = cv::Mat4b(r.depth.size(), cv::Vec4b(20, 20, 24, 255));
      tintByLabel(image, s.user_map, every_user, 1.0f);
      break;
  }
  view_.upload(image);
}

void SegmentationPanel::drawOverlay(const FrameResult& r) const {
  const UserSegment& s = r.segment;
  ImDrawList* list = view_.beginOverlay();
  if (show_contours_) {
    std::vector<ImVec2> points;
    for (std::size_t i = 0; i < s.contours.size(); ++i) {
      const auto& contour = s.contours[i];
      if (contour.size() < 3) continue;
      bool is_user = false;
      for (const UserInfo& user : s.users) is_user |= user.contour == static_cast<int>(i);
      // Every other point is plenty at screen scale.
      const std::size_t stride = contour.size() > 400 ? 2 : 1;
      points.clear();
      for (std::size_t k = 0; k < contour.size(); k += stride) points.push_back(view_.toScreen(contour[k]));
      list->AddPolyline(points.data(), static_cast<int>(points.size()),
                        is_user ? IM_COL32(255, 255, 255, 230) : IM_COL32(255, 200, 60, 150), ImDrawFlags_Closed,
                        is_user ? 1.5f : 1.0f);
    }
  }
  for (const UserInfo& user : s.users) {
    const ImVec2 at = view_.toScreen(user.centroid);
    const std::string label = "user " + std::to_string(user.id) + (user.id == s.user_id ? " (tracked)" : "");
    list->AddText(ImVec2(at.x + 1, at.y + 1), IM_COL32(0, 0, 0, 255), label.c_str());
    list->AddText(at, toImColor(user.id == s.user_id ? kTracked : idColor(user.id)), label.c_str());
  }
  view_.endOverlay();
}

// The segmenter's decisions for one pixel (core/pipeline/pixel_explanation).
void SegmentationPanel::explainPixel(const FrameResult& r, cv::Point p) const {
  const SegmentationPixelInfo info = explainSegmentationPixel(r, p, threshold_m_);
  ImGui::Text("(%d, %d)  depth %d mm  background %s", p.x, p.y, info.depth_mm,
              info.background_mm < 0 ? "none" : (std::to_string(info.background_mm) + " mm").c_str());
  ImGui::TextUnformatted(info.text.c_str());
}

}  // namespace opensf::ui
