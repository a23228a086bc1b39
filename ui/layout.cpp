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
  // The middle is a 2x2 grid of the 2D views; the 3D view, timing, ground
  // truth and help stack on the right.
  const float half_width = centre * 0.5f;
  const float half_height = height * 0.5f;
  const float view3d_height = height * 0.40f;
  const float timing_height = height * 0.25f;
  const float truth_height = height * 0.20f;

  const float recorder_height = 120.0f;
  if (title == "Source") return {{0, top}, {left, source_height}};
  if (title == "Recorder") return {{0, top + source_height}, {left, recorder_height}};
  if (title == "Parameters")
    return {{0, top + source_height + recorder_height}, {left, height - source_height - recorder_height}};
  if (title == "Depth") return {{left, top}, {half_width, half_height}};
  if (title == "Segmentation") return {{left + half_width, top}, {half_width, half_height}};
  if (title == "Geodesic") return {{left, top + half_height}, {half_width, height - half_height}};
  if (title == "Features") return {{left + half_width, top + half_height}, {half_width, height - half_height}};
  const float x = left + centre;
  float y = top;
  if (title == "3D View") return {{x, y}, {right, view3d_height}};
  y += view3d_height;
  if (title == "Timing") return {{x, y}, {right, timing_height}};
  y += timing_height;
  if (title == "Ground truth") return {{x, y}, {right, truth_height}};
  y += truth_height;
  if (title == "Help") return {{x, y}, {right, bottom - y}};
  if (title == "Playback") return {{0, bottom}, {display.x, kPlaybackHeight}};
  return {{display.x * 0.3f, display.y * 0.3f}, {display.x * 0.4f, display.y * 0.4f}};
}

}  // namespace opensf::ui
