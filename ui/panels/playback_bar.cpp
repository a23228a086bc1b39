#include "ui/panels/playback_bar.h"

#include <cmath>
#include <cstdio>

#include "core/session/session_command.h"

namespace opensf::ui {
namespace {

struct SpeedChoice {
  const char* label;
  double speed;  // <= 0: as fast as possible
};

constexpr SpeedChoice kSpeeds[] = {{"x0.25", 0.25}, {"x0.5", 0.5}, {"x1", 1.0},
                                   {"x2", 2.0},     {"x4", 4.0},   {"as fast as possible", 0.0}};

bool button(const char* label, const char* tooltip) {
  const bool pressed = ImGui::Button(label);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tooltip);
  ImGui::SameLine();
  return pressed;
}

}  // namespace

PlaybackBar::PlaybackBar() : Panel("Playback", true) {}

void PlaybackBar::drawContents(UiContext& ctx) {
  const bool has_source = !ctx.status.source_name.empty();
  ImGui::BeginDisabled(!has_source);
  drawButtons(ctx);
  drawSeekSlider(ctx);
  drawSpeedAndRepeat(ctx);
  ImGui::EndDisabled();
}

void PlaybackBar::drawButtons(UiContext& ctx) {
  TrackingSession& session = ctx.session;
  const bool seekable = ctx.status.seekable;
  ImGui::BeginDisabled(!seekable);
  if (button("|<", "First frame (Home)")) session.post(command::First{});
  if (button("-10", "10 frames back (Shift+Left)")) session.post(command::Step{-10});
  if (button("-1", "One frame back (Left)")) session.post(command::Step{-1});
  ImGui::EndDisabled();
  if (button(ctx.status.playing ? "Pause" : " Play", "Play / pause (Space)")) session.post(command::TogglePlay{});
  if (button("+1", "One frame forward (Right)")) session.post(command::Step{1});
  if (button("+10", "10 frames forward (Shift+Right)")) session.post(command::Step{10});
  ImGui::BeginDisabled(!seekable);
  if (button(">|", "Last frame (End)")) session.post(command::Last{});
  ImGui::EndDisabled();
}

void PlaybackBar::drawSeekSlider(UiContext& ctx) {
  const std::int64_t count = ctx.status.frame_count;
  char label[96];
  if (count > 0)
    std::snprintf(label, sizeof label, "frame %lld / %lld   t = %.3f s", static_cast<long long>(ctx.status.frame_index),
                  static_cast<long long>(count - 1), ctx.status.timestamp);
  else
    std::snprintf(label, sizeof label, "frame %lld   t = %.3f s", static_cast<long long>(ctx.status.frame_index),
                  ctx.status.timestamp);
  const float rest = ImGui::GetContentRegionAvail().x - 290.0f;
  ImGui::SetNextItemWidth(std::max(120.0f, rest));
  if (ctx.status.seekable && count > 0) {
    // Follow the session, except while the user drags the slider.
    if (!seek_active_) seek_drag_ = static_cast<int>(std::max<std::int64_t>(0, ctx.status.frame_index));
    if (ImGui::SliderInt("##seek", &seek_drag_, 0, static_cast<int>(count - 1), label, ImGuiSliderFlags_AlwaysClamp))
      ctx.session.post(command::Seek{seek_drag_});
    seek_active_ = ImGui::IsItemActive();
  } else {
    ImGui::ProgressBar(0.0f, ImVec2(std::max(120.0f, rest), 0), label);
  }
  ImGui::SameLine();
}

void PlaybackBar::drawSpeedAndRepeat(UiContext& ctx) {
  const SpeedChoice* current = &kSpeeds[2];
  for (const SpeedChoice& choice : kSpeeds)
    if (std::abs(choice.speed - ctx.status.speed) < 1e-9 || (choice.speed <= 0 && ctx.status.speed <= 0)) current = &choice;
  ImGui::SetNextItemWidth(150);
  if (ImGui::BeginCombo("##speed", current->label)) {
    for (const SpeedChoice& choice : kSpeeds)
      if (ImGui::Selectable(choice.label, &choice == current)) ctx.session.post(command::SetSpeed{choice.speed});
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Playback speed, paced by the recording's timestamps");
  ImGui::SameLine();
  bool repeat = ctx.status.repeat;
  if (ImGui::Checkbox("repeat", &repeat)) ctx.session.post(command::SetRepeat{repeat});
}

}  // namespace opensf::ui
