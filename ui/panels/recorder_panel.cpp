#include "ui/panels/recorder_panel.h"

#include <cctype>
#include <ctime>

#include <imgui_stdlib.h>

#include "core/session/session_command.h"

namespace opensf::ui {
namespace {

// "synthetic:wave_right" -> "synthetic-wave_right"; a path -> its last part.
std::string shortName(const std::string& source) {
  std::string name = std::filesystem::path(source).filename().string();
  if (name.empty()) name = source;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '-';
  return name.empty() ? "recording" : name;
}

}  // namespace

RecorderPanel::RecorderPanel() : Panel("Recorder", true) {
  std::error_code ec;
  const auto cwd = std::filesystem::current_path(ec);
  parent_ = ((ec ? std::filesystem::path(".") : cwd) / "recordings").string();
}

std::filesystem::path RecorderPanel::newTarget(const SessionStatus& status, const std::string& extension) const {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", &local);
  const std::string base = shortName(status.source_name) + "-" + stamp;
  std::filesystem::path folder = std::filesystem::path(parent_) / (base + extension);
  // Two recordings within one second get their own folders.
  for (int n = 2; std::filesystem::exists(folder); ++n)
    folder = std::filesystem::path(parent_) / (base + "-" + std::to_string(n) + extension);
  return folder;
}

void RecorderPanel::toggle(UiContext& ctx) {
  if (ctx.status.recording) {
    ctx.session.post(command::StopRecording{});
    ctx.status_line.show("recording stopped");
  } else if (ctx.status.source_name.empty()) {
    ctx.status_line.show("nothing to record: open a source first", true);
  } else {
    const auto folder = newTarget(ctx.status, oni_ && ctx.status.can_record_oni ? ".oni" : "");
    ctx.session.post(command::StartRecording{folder});
    ctx.status_line.show("recording to " + folder.string());
  }
}

void RecorderPanel::drawContents(UiContext& ctx) {
  const SessionStatus& s = ctx.status;
  ImGui::BeginDisabled(s.recording);
  ImGui::SetNextItemWidth(-90);
  ImGui::InputText("folder", &parent_);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Each recording is a new folder (or .oni file) in here, named by source and time.");
  if (s.can_record_oni) {
    ImGui::BeginDisabled(s.recording);
    int target = oni_ ? 1 : 0;
    const char* targets[] = {"recording folder", ".oni (OpenNI2)"};
    ImGui::SetNextItemWidth(-90);
    if (ImGui::Combo("target", &target, targets, IM_ARRAYSIZE(targets))) oni_ = target == 1;
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Folder: the project's format (depth PNGs, any source, plays back frame-exact).\n"
                        ".oni: OpenNI2's own recorder on the device's streams; the preset goes beside it\n"
                        "as FILE.oni.preset.json.");
  }
  if (ImGui::Button(s.recording ? "Stop (R)" : "Record (R)")) toggle(ctx);
  ImGui::SameLine();
  if (s.recording) {
    ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "REC");
    ImGui::SameLine();
  }
  if (s.recording || !s.recording_folder.empty()) {
    if (s.recording_oni)
      ImGui::Text("%.1f s, %lld frames shown (OpenNI2 writes every streamed frame)", s.recording_seconds,
                  static_cast<long long>(s.recording_written));
    else
      ImGui::Text("%.1f s, %lld written, %lld dropped", s.recording_seconds,
                  static_cast<long long>(s.recording_written), static_cast<long long>(s.recording_dropped));
    ImGui::TextWrapped("%s", s.recording_folder.c_str());
    if (!s.recording && ImGui::SmallButton("Open the recording")) ctx.session.post(command::Open{s.recording_folder});
  } else {
    ImGui::TextDisabled("not recording");
  }
}

}  // namespace opensf::ui
