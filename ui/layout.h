#pragma once
// The default window layout, in one place: a left column (source,
// recorder, parameters), the 2D views (depth, segmentation, geodesic, features) as a
// grid in the middle, the 3D view, timing, ground truth and help on the
// right, the playback bar and status line along the bottom. Computed from the
// display size so 1280x800 and bigger screens both start tidy.
#include <string_view>

#include <imgui.h>

namespace opensf::ui {

struct WindowRect {
  ImVec2 pos;
  ImVec2 size;
};

inline constexpr float kPlaybackHeight = 62.0f;
inline constexpr float kStatusHeight = 24.0f;

// The default place of the window titled `title` on a display of `display`.
WindowRect defaultWindowRect(std::string_view title, ImVec2 display);

}  // namespace opensf::ui
