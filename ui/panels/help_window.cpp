#include "ui/panels/help_window.h"

namespace opensf::ui {
namespace {

constexpr const char* kKeys[][2] = {
    {"Space", "play / pause"},
    {"Left / Right", "one frame back / forward"},
    {"Shift+Left / Right", "10 frames back / forward"},
    {"Home / End", "first / last frame"},
    {"F", "fit / reset the 3D view"},
    {"R", "start / stop recording (Recorder window)"},
    {"F1", "show / hide this help"},
    {"Ctrl+Q", "quit"},
};

}  // namespace

HelpWindow::HelpWindow() : Panel("Help", true) {}

void HelpWindow::drawContents(UiContext&) {
  if (ImGui::BeginTable("##keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("key", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("does", ImGuiTableColumnFlags_WidthStretch);
    for (const auto& key : kKeys) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(key[0]);
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%s", key[1]);
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("Keys act when no text field is being edited.");
  ImGui::TextWrapped("3D view: drag to orbit, right-drag to pan, wheel to zoom. Hover the depth view for a "
                     "pixel's depth and 3D point. Parameters: hover a name for its meaning; values that differ "
                     "from the defaults are highlighted. docs/user-guide.md has more.");
}

}  // namespace opensf::ui
