#pragma once
// The workbench's windows: the panels, the main menu (View shows/hides each
// panel, "Reset layout"), the status line, and the keys. It draws one UI
// frame at a time between ImGui::NewFrame() and ImGui::Render(); all it does
// to the session is post commands and read snapshots.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/session/tracking_session.h"
#include "ui/panel.h"
#include "ui/ui_context.h"

struct ImGuiSettingsHandler;
struct ImGuiTextBuffer;
struct ImGuiContext;

namespace opensf::ui {

class View3DPanel;
class RecorderPanel;

class Workbench {
 public:
  Workbench(TrackingSession& session, std::filesystem::path shader_dir);
  ~Workbench();
  Workbench(const Workbench&) = delete;
  Workbench& operator=(const Workbench&) = delete;

  // Adds the panels' shown/hidden state to ImGui's .ini; call after
  // ImGui::CreateContext() and before the first frame.
  void installSettingsHandler();
  // From the window's key callback: every press is kept, even one released
  // within the same frame, and handled at the next frame.
  void queueKey(int key, int mods);
  void drawFrame(double ui_frame_ms);

  bool quitRequested() const { return quit_requested_; }
  void showAllPanels();
  // The View menu's "Reset layout": every window at its default place and
  // size, shown or hidden as by default (applied at the next frame).
  void resetLayout();
  // A script's view option ("colour", "limits"): the 3D view's controls.
  void setViewOption(const std::string& option, int value);
  StatusLine& statusLine() { return status_line_; }
  // The titles of the top-level windows drawn in the last frame.
  static std::vector<std::string> drawnWindowTitles();
  // CPU milliseconds each panel took to build, one entry per frame drawn
  // (for --measure-frames; the GPU's share shows in the swap).
  const std::vector<std::pair<std::string, std::vector<double>>>& panelTimes() const { return panel_ms_; }

 private:
  struct KeyPress {
    int key;
    int mods;
  };
  void drawMainMenu(UiContext& ctx);
  void drawStatusBar(const UiContext& ctx);
  void handleKeys(UiContext& ctx);
  void handleKey(const KeyPress& press, UiContext& ctx);
  void noteNewErrors(const SessionStatus& status);
  Panel* panel(const std::string& title) const;

  static void* readOpen(ImGuiContext*, ImGuiSettingsHandler*, const char* name);
  static void readLine(ImGuiContext*, ImGuiSettingsHandler* handler, void*, const char* line);
  static void writeAll(ImGuiContext*, ImGuiSettingsHandler* handler, ImGuiTextBuffer* out);

  TrackingSession& session_;
  std::filesystem::path shader_dir_;
  std::vector<std::unique_ptr<Panel>> panels_;
  View3DPanel* view3d_ = nullptr;
  RecorderPanel* recorder_ = nullptr;
  StatusLine status_line_;
  FrameImages frame_images_;
  std::vector<KeyPress> keys_;
  std::vector<std::pair<std::string, std::vector<double>>> panel_ms_;  // by panel, as panels_
  std::uint64_t errors_seen_ = 0;
  bool reset_layout_ = false;
  bool quit_requested_ = false;
};

}  // namespace opensf::ui
