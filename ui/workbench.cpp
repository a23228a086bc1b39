#include "ui/workbench.h"

#include <chrono>
#include <cstring>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>  // ImGuiSettingsHandler, the window list

#include "core/session/session_command.h"
#include "ui/panels/depth_panel.h"
#include "ui/panels/features_panel.h"
#include "ui/panels/geodesic_panel.h"
#include "ui/panels/ground_truth_panel.h"
#include "ui/panels/help_window.h"
#include "ui/panels/parameters_panel.h"
#include "ui/panels/playback_bar.h"
#include "ui/panels/recorder_panel.h"
#include "ui/panels/segmentation_panel.h"
#include "ui/panels/source_panel.h"
#include "ui/panels/timing_panel.h"
#include "ui/panels/view3d_panel.h"

namespace opensf::ui {
namespace {

constexpr const char* kSettingsType = "OpenSF";

}  // namespace

Workbench::Workbench(TrackingSession& session, std::filesystem::path shader_dir)
    : session_(session), shader_dir_(std::move(shader_dir)) {
  panels_.push_back(std::make_unique<SourcePanel>());
  auto recorder = std::make_unique<RecorderPanel>();
  recorder_ = recorder.get();
  panels_.push_back(std::move(recorder));
  panels_.push_back(std::make_unique<ParametersPanel>());
  panels_.push_back(std::make_unique<DepthPanel>());
  panels_.push_back(std::make_unique<SegmentationPanel>());
  panels_.push_back(std::make_unique<GeodesicPanel>());
  panels_.push_back(std::make_unique<FeaturesPanel>());
  auto view3d = std::make_unique<View3DPanel>();
  view3d_ = view3d.get();
  panels_.push_back(std::move(view3d));
  panels_.push_back(std::make_unique<TimingPanel>());
  panels_.push_back(std::make_unique<GroundTruthPanel>());
  panels_.push_back(std::make_unique<HelpWindow>());
  panels_.push_back(std::make_unique<PlaybackBar>());
}

// Saves the layout while the panels' visibility can still be written, then
// takes the .ini section out of ImGui: the window (and ImGui) outlive this.
Workbench::~Workbench() {
  if (ImGui::GetCurrentContext() == nullptr) return;
  ImGuiIO& io = ImGui::GetIO();
  if (io.IniFilename != nullptr && ImGui::GetCurrentContext()->SettingsLoaded)
    ImGui::SaveIniSettingsToDisk(io.IniFilename);
  io.IniFilename = nullptr;
  auto& handlers = ImGui::GetCurrentContext()->SettingsHandlers;
  for (int i = 0; i < handlers.Size; ++i)
    if (handlers[i].UserData == this) {
      handlers.erase(handlers.Data + i);
      break;
    }
}

void Workbench::installSettingsHandler() {
  ImGuiSettingsHandler handler;
  handler.TypeName = kSettingsType;
  handler.TypeHash = ImHashStr(kSettingsType);
  handler.ReadOpenFn = &Workbench::readOpen;
  handler.ReadLineFn = &Workbench::readLine;
  handler.WriteAllFn = &Workbench::writeAll;
  handler.UserData = this;
  ImGui::GetCurrentContext()->SettingsHandlers.push_back(handler);
}

void* Workbench::readOpen(ImGuiContext*, ImGuiSettingsHandler* handler, const char* name) {
  return std::strcmp(name, "Panels") == 0 ? handler->UserData : nullptr;
}

// "Title=1" per panel: shown (1) or hidden (0) when the workbench last closed.
void Workbench::readLine(ImGuiContext*, ImGuiSettingsHandler* handler, void*, const char* line) {
  auto* self = static_cast<Workbench*>(handler->UserData);
  const char* eq = std::strrchr(line, '=');
  if (eq == nullptr) return;
  if (Panel* p = self->panel(std::string(line, eq))) p->visible() = eq[1] == '1';
}

void Workbench::writeAll(ImGuiContext*, ImGuiSettingsHandler* handler, ImGuiTextBuffer* out) {
  const auto* self = static_cast<const Workbench*>(handler->UserData);
  out->appendf("[%s][Panels]\n", kSettingsType);
  for (const auto& p : self->panels_) out->appendf("%s=%d\n", p->title().c_str(), p->visible() ? 1 : 0);
  out->append("\n");
}

Panel* Workbench::panel(const std::string& title) const {
  for (const auto& p : panels_)
    if (p->title() == title) return p.get();
  return nullptr;
}

void Workbench::queueKey(int key, int mods) { keys_.push_back({key, mods}); }

void Workbench::showAllPanels() {
  for (auto& p : panels_) p->visible() = true;
}

void Workbench::resetLayout() {
  for (auto& p : panels_) p->visible() = p->visibleByDefault();
  reset_layout_ = true;
  ImGui::MarkIniSettingsDirty();
}

void Workbench::setViewOption(const std::string& option, int value) {
  if (option == "colour") view3d_->setColorByUser(value != 0);
  if (option == "limits") view3d_->setShowLimits(value != 0);
}

void Workbench::drawFrame(double ui_frame_ms) {
  UiContext ctx{session_,     session_.latestResult(), session_.status(), shader_dir_, status_line_,
                frame_images_, ui_frame_ms,            reset_layout_};
  reset_layout_ = false;
  noteNewErrors(ctx.status);
  handleKeys(ctx);
  drawMainMenu(ctx);
  if (panel_ms_.empty())
    for (const auto& p : panels_) panel_ms_.push_back({p->title(), {}});
  for (std::size_t i = 0; i < panels_.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    panels_[i]->draw(ctx);
    std::vector<double>& ms = panel_ms_[i].second;
    if (ms.size() >= 100000) ms.clear();  // a long interactive run: only --measure-frames reads them
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  drawStatusBar(ctx);
}

void Workbench::noteNewErrors(const SessionStatus& status) {
  if (status.error_count == errors_seen_) return;
  errors_seen_ = status.error_count;
  status_line_.show(status.error, true);
}

void Workbench::drawMainMenu(UiContext& ctx) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open source...")) {
      panel("Source")->visible() = true;
      ImGui::SetWindowFocus("Source");
    }
    if (ImGui::MenuItem("Presets...")) {
      panel("Parameters")->visible() = true;
      ImGui::SetWindowFocus("Parameters");
    }
    if (ImGui::MenuItem(ctx.status.recording ? "Stop recording" : "Record", "R")) recorder_->toggle(ctx);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) quit_requested_ = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    for (auto& p : panels_)
      if (ImGui::MenuItem(p->title().c_str(), nullptr, &p->visible())) ImGui::MarkIniSettingsDirty();
    ImGui::Separator();
    if (ImGui::MenuItem("Reset 3D view", "F")) view3d_->resetView();
    if (ImGui::MenuItem("Reset layout")) resetLayout();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keys", "F1", &panel("Help")->visible())) ImGui::MarkIniSettingsDirty();
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

void Workbench::drawStatusBar(const UiContext& ctx) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0, display.y - kStatusHeight));
  ImGui::SetNextWindowSize(ImVec2(display.x, kStatusHeight));
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                 ImGuiWindowFlags_NoNav;
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 4));
  if (ImGui::Begin("##status", nullptr, flags)) {
    const SessionStatus& s = ctx.status;
    if (s.source_name.empty())
      ImGui::TextDisabled("no source");
    else
      ImGui::Text("%s  frame %lld%s  %s", s.playing ? "playing" : "paused", static_cast<long long>(s.frame_index),
                  s.frame_count > 0 ? (" / " + std::to_string(s.frame_count - 1)).c_str() : "",
                  s.playing ? (std::to_string(static_cast<int>(s.tracking_fps + 0.5)) + " fps").c_str() : "");
    if (s.recording) {
      ImGui::SameLine(0, 16);
      ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "REC %lld", static_cast<long long>(s.recording_written));
    }
    ImGui::SameLine(0, 24);
    const std::string& text = status_line_.text().empty() ? s.message : status_line_.text();
    if (status_line_.isError())
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", text.c_str());
    else
      ImGui::TextUnformatted(text.c_str());
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

void Workbench::handleKeys(UiContext& ctx) {
  std::vector<KeyPress> keys;
  keys.swap(keys_);
  // Typing in a text field (a source name, a preset path) is not a command.
  if (ImGui::GetIO().WantTextInput) return;
  for (const KeyPress& press : keys) handleKey(press, ctx);
}

void Workbench::handleKey(const KeyPress& press, UiContext& ctx) {
  const bool shift = (press.mods & GLFW_MOD_SHIFT) != 0;
  const std::int64_t stride = shift ? 10 : 1;
  switch (press.key) {
    case GLFW_KEY_SPACE: session_.post(command::TogglePlay{}); break;
    case GLFW_KEY_RIGHT: session_.post(command::Step{stride}); break;
    case GLFW_KEY_LEFT: session_.post(command::Step{-stride}); break;
    case GLFW_KEY_HOME: session_.post(command::First{}); break;
    case GLFW_KEY_END: session_.post(command::Last{}); break;
    case GLFW_KEY_F:
      view3d_->resetView();
      ctx.status_line.show("3D view reset");
      break;
    case GLFW_KEY_R: recorder_->toggle(ctx); break;
    case GLFW_KEY_F1: panel("Help")->visible() = !panel("Help")->visible(); break;
    case GLFW_KEY_Q:
      if ((press.mods & GLFW_MOD_CONTROL) != 0) quit_requested_ = true;
      break;
    default: break;
  }
}

std::vector<std::string> Workbench::drawnWindowTitles() {
  std::vector<std::string> titles;
  for (const ImGuiWindow* window : ImGui::GetCurrentContext()->Windows) {
    const bool child = (window->Flags & (ImGuiWindowFlags_ChildWindow | ImGuiWindowFlags_Tooltip |
                                         ImGuiWindowFlags_Popup)) != 0;
    if (child || !window->Active) continue;
    const std::string name = window->Name;
    if (name.rfind("##", 0) == 0 || name.rfind("Debug##", 0) == 0) continue;
    titles.push_back(name);
  }
  return titles;
}

}  // namespace opensf::ui
