#include "ui/panels/features_panel.h"

#include <algorithm>
#include <iterator>
#include <string>

#include "ui/panels/track_verdict_text.h"

namespace opensf::ui {
namespace {

constexpr std::size_t kHistoryFrames = 200;

std::string labelOf(const FrameResult& r, int track_id) {
  const std::string_view label = r.skeleton.labelOf(track_id);
  return label.empty() ? "none" : std::string(label);
}

// Every role the classifier looked at for the track, with its reason.
void verdictTooltip(const FrameResult& r, const Track& t) {
  ImGui::BeginTooltip();
  ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(toImColor(idColor(t.id))), "track %d: %s", t.id,
                     labelOf(r, t.id).c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("(%s, age %d, geodesic %.2f m)", t.state == TrackState::Measured ? "measured" : "extrapolated",
                      t.age, t.geodesic);
  const TrackVerdict* v = r.skeleton.verdictOf(t.id);
  if (!v) {
    ImGui::TextUnformatted(r.skeleton.fitted ? "no verdict" : "not classified: the skeleton is not fitted");
  } else {
    ImGui::TextUnformatted(verdictSummary(*v).c_str());
    ImGui::Separator();
    for (int role = 1; role < kFeatureRoleCount; ++role) {
      const std::string line = roleCheckText(static_cast<FeatureRole>(role), v->checks[static_cast<std::size_t>(role)]);
      if (!line.empty()) ImGui::BulletText("%s", line.c_str());
    }
  }
  ImGui::EndTooltip();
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
  if (const Track* t = hoveredTrack(*ctx.result)) verdictTooltip(*ctx.result, *t);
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

const Track* FeaturesPanel::hoveredTrack(const FrameResult& r) const {
  const auto mouse = view_.hovered();
  if (!mouse) return nullptr;
  // Within 8 screen pixels of the track's marker, the nearest.
  const float reach = 8.0f / std::max(view_.pixelsPerImagePixel(), 1e-3f);
  const Track* best = nullptr;
  float best_d2 = reach * reach;
  for (const Track& t : r.tracks) {
    const float du = t.pixel.x - static_cast<float>(mouse->x), dv = t.pixel.y - static_cast<float>(mouse->y);
    if (du * du + dv * dv <= best_d2) {
      best_d2 = du * du + dv * dv;
      best = &t;
    }
  }
  return best;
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
  if (!ImGui::BeginTable("tracks", 9, flags | ImGuiTableFlags_ScrollX, ImGui::GetContentRegionAvail())) return;
  ImGui::TableSetupScrollFreeze(1, 1);
  for (const char* h : {"id", "label", "why (hover: every role)", "state", "age", "measured", "lost", "speed m/f",
                        "geodesic m"})
    ImGui::TableSetupColumn(h);
  ImGui::TableHeadersRow();
  for (const Track& t : r.tracks) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(toImColor(idColor(t.id))), "%d", t.id);
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(labelOf(r, t.id).c_str());
    ImGui::TableNextColumn();
    const TrackVerdict* v = r.skeleton.verdictOf(t.id);
    ImGui::TextUnformatted(v ? verdictSummary(*v).c_str() : "not classified: no user to fit");
    if (ImGui::IsItemHovered()) verdictTooltip(r, t);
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
