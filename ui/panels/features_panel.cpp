#include "ui/panels/features_panel.h"

#include <algorithm>
#include <iterator>
#include <string>

namespace opensf::ui {
namespace {

constexpr std::size_t kHistoryFrames = 200;

std::string labelOf(const FrameResult& r, int track_id) {
  const std::string_view label = r.skeleton.labelOf(track_id);
  return label.empty() ? "none" : std::string(label);
}

}  // namespace

void FeaturesPanel::drawContents(UiContext& ctx) {
  ImGui::SetNextItemWidth(110);
  ImGui::SliderInt("trail", &trail_frames_, 0, 100, "%d frames");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  ImGui::SliderFloat("velocity", &velocity_scale_, 0, 30, "x%.0f frames");
  ImGui::SameLine();
  ImGui::Checkbox("measured", &show_measured_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Also mark each track's last measured feature (x).");
  if (!ctx.result || ctx.result->depth.empty()) {
    ImGui::TextDisabled("No frame yet: open a source (Source window).");
    return;
  }
  if (ctx.result != shown_) {
    cv::Mat4b image = ctx.images.greyDepthOf(ctx.result).clone();
    tint(image, ctx.result->segment.user_mask, {60, 120, 200}, 0.35f);
    view_.upload(image);
    remember(*ctx.result);
    shown_ = ctx.result;
  }
  const float table_height = std::min(ImGui::GetContentRegionAvail().y * 0.35f,
                                      ImGui::GetTextLineHeightWithSpacing() * (2.5f + ctx.result->tracks.size()));
  view_.draw(table_height);
  drawOverlay(*ctx.result);
  drawTable(*ctx.result);
}

void FeaturesPanel::remember(const FrameResult& r) {
  std::vector<TrailPoint>& points = history_[r.index];
  points.clear();
  for (const Track& t : r.tracks) points.push_back({t.id, t.pixel});
  while (history_.size() > kHistoryFrames) {
    // Drop the entry furthest from the frame on show.
    const auto first = history_.begin();
    const auto last = std::prev(history_.end());
    history_.erase(r.index - first->first >= last->first - r.index ? first : last);
  }
}

void FeaturesPanel::drawOverlay(const FrameResult& r) const {
  ImDrawList* list = view_.beginOverlay();
  // Trails: consecutive frames before this one that were shown.
  for (const Track& t : r.tracks) {
    std::vector<ImVec2> trail{view_.toScreen(t.pixel)};
    for (std::int64_t i = r.index - 1; i >= r.index - trail_frames_; --i) {
      const auto it = history_.find(i);
      if (it == history_.end()) break;
      const TrailPoint* found = nullptr;
      for (const TrailPoint& p : it->second)
        if (p.id == t.id) found = &p;
      if (!found) break;
      trail.push_back(view_.toScreen(found->pixel));
    }
    if (trail.size() > 1)
      list->AddPolyline(trail.data(), static_cast<int>(trail.size()), toImColor(idColor(t.id), 160), 0, 1.5f);
  }
  for (const Track& t : r.tracks) {
    const ImU32 color = toImColor(idColor(t.id));
    const ImVec2 at = view_.toScreen(t.pixel);
    if (t.state == TrackState::Measured)
      list->AddCircleFilled(at, 5, color);
    else
      list->AddCircle(at, 5, color, 0, 2);
    if (show_measured_) {
      const Eigen::Vector2f m = r.intrinsics.project(t.measured);
      const ImVec2 ms = view_.toScreen(m.x(), m.y());
      list->AddLine(ImVec2(ms.x - 3, ms.y - 3), ImVec2(ms.x + 3, ms.y + 3), color);
      list->AddLine(ImVec2(ms.x - 3, ms.y + 3), ImVec2(ms.x + 3, ms.y - 3), color);
    }
    if (velocity_scale_ > 0 && t.position.z() > 0) {
      const Eigen::Vector2f ahead = r.intrinsics.project(t.position + t.velocity * velocity_scale_);
      list->AddLine(at, view_.toScreen(ahead.x(), ahead.y()), IM_COL32(255, 255, 255, 220), 1.5f);
    }
    const std::string label = std::to_string(t.id) + " " + labelOf(r, t.id);
    list->AddText(ImVec2(at.x + 7, at.y - 7), IM_COL32(0, 0, 0, 255), label.c_str());
    list->AddText(ImVec2(at.x + 6, at.y - 8), color, label.c_str());
  }
  if (r.features.has_torso) {
    const ImVec2 c = view_.toScreen(r.features.torso_pixel);
    list->AddRect(ImVec2(c.x - 4, c.y - 4), ImVec2(c.x + 4, c.y + 4), IM_COL32(255, 255, 255, 255), 0, 0, 2);
  }
  view_.endOverlay();
}

void FeaturesPanel::drawTable(const FrameResult& r) const {
  if (r.tracks.empty()) {
    ImGui::TextDisabled("no tracks on frame %lld (%zu features)", static_cast<long long>(r.index),
                        r.features.points.size());
    return;
  }
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("tracks", 8, flags, ImGui::GetContentRegionAvail())) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  for (const char* h : {"id", "label", "state", "age", "measured", "lost", "speed m/f", "geodesic m"})
    ImGui::TableSetupColumn(h);
  ImGui::TableHeadersRow();
  for (const Track& t : r.tracks) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(toImColor(idColor(t.id))), "%d", t.id);
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(labelOf(r, t.id).c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(t.state == TrackState::Measured ? "measured" : "extrapolated");
    ImGui::TableNextColumn();
    ImGui::Text("%d", t.age);
    ImGui::TableNextColumn();
    ImGui::Text("%d", t.measured_frames);
    ImGui::TableNextColumn();
    ImGui::Text("%d", t.lost_frames);
    ImGui::TableNextColumn();
    ImGui::Text("%.3f", t.speed);
    ImGui::TableNextColumn();
    ImGui::Text("%.2f", t.geodesic);
  }
  ImGui::EndTable();
}

}  // namespace opensf::ui
