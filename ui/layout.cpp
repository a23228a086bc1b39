#include "ui/layout.h"

#include <algorithm>

namespace opensf::ui {

WindowRect defaultWindowRect(std::string_view title, ImVec2 display) {
  const float top = ImGui::GetFrameHeight();  // the main menu bar
  const float bottom = display.y - kPlaybackHeight - kStatusHeight;
  const float height = bottom - top;
  // The parameter names need the wider column; timing and help fit a narrower one.
  const float left = std::clamp(display.x * 0.29f, 280.0f, 460.0f);
  const float right = std::clamp(display.x * 0.23f, 260.0f, 400.0f);
  const float centre = display.x - left - right;
  const float source_height = std::min(230.0f, height * 0.35f);
  const float timing_height = height * 0.62f;
  const float depth_height = height * 0.5f;

  if (title == "Source") return {{0, top}, {left, source_height}};
  if (title == "Parameters") return {{0, top + source_height}, {left, height - source_height}};
  if (title == "Depth") return {{left, top}, {centre, depth_height}};
  if (title == "3D View") return {{left, top + depth_height}, {centre, height - depth_height}};
  if (title == "Timing") return {{left + centre, top}, {right, timing_height}};
  if (title == "Help") return {{left + centre, top + timing_height}, {right, height - timing_height}};
  if (title == "Playback") return {{0, bottom}, {display.x, kPlaybackHeight}};
  return {{display.x * 0.3f, display.y * 0.3f}, {display.x * 0.4f, display.y * 0.4f}};
}

}  // namespace opensf::ui
