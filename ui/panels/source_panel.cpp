#include "ui/panels/source_panel.h"

#include <algorithm>

#include <imgui_stdlib.h>

#include "core/session/session_command.h"

namespace opensf::ui {
namespace {

bool isListedFile(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  return ext == ".png" || ext == ".oni";
}

}  // namespace

SourcePanel::SourcePanel() : Panel("Source", true) {
  std::error_code ec;
  browse(std::filesystem::current_path(ec));
}

void SourcePanel::drawContents(UiContext& ctx) {
  drawOpenControls(ctx);
  drawInfo(ctx);
  if (ImGui::CollapsingHeader("Browse", show_browser_ ? ImGuiTreeNodeFlags_DefaultOpen : 0)) drawBrowser(ctx);
}

void SourcePanel::drawOpenControls(UiContext& ctx) {
  ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 50.0f));
  const bool entered = ImGui::InputTextWithHint("##name", "folder, file.png, synthetic:demo", &name_,
                                                ImGuiInputTextFlags_EnterReturnsTrue);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("A recording folder, a depth .png, a .oni file, openni[:URI], freenect[:N] or synthetic[:CLIP]");
  ImGui::SameLine();
  if (ImGui::Button("Open") || entered) open(ctx, name_);
}

void SourcePanel::drawInfo(const UiContext& ctx) const {
  const SessionStatus& s = ctx.status;
  if (s.source_name.empty()) {
    ImGui::TextDisabled("No source open.");
  } else {
    ImGui::TextWrapped("%s", s.source_name.c_str());
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s, %lld frames", s.source_description.c_str(), static_cast<long long>(s.frame_count));
    ImGui::PopStyleColor();
    for (const std::string& note : s.source_notes) ImGui::TextWrapped("note: %s", note.c_str());
  }
  if (!s.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("Error: %s", s.error.c_str());
    ImGui::PopStyleColor();
  }
}

void SourcePanel::drawBrowser(UiContext& ctx) {
  ImGui::TextWrapped("%s", browse_dir_.string().c_str());
  if (ImGui::SmallButton("Up")) browse(browse_dir_.parent_path());
  ImGui::SameLine();
  if (ImGui::SmallButton("Open this folder")) open(ctx, browse_dir_.string());
  if (!browse_error_.empty()) ImGui::TextColored({1.0f, 0.45f, 0.4f, 1.0f}, "%s", browse_error_.c_str());
  ImGui::BeginChild("##entries", ImVec2(0, 0), true);
  std::filesystem::path go_to;
  for (const Entry& entry : entries_) {
    const std::string label = entry.is_directory ? entry.name + "/" : entry.name;
    if (ImGui::Selectable(label.c_str(), false, ImGuiSelectableFlags_AllowDoubleClick)) {
      const std::filesystem::path path = browse_dir_ / entry.name;
      if (entry.is_directory && ImGui::IsMouseDoubleClicked(0)) {
        open(ctx, path.string());
      } else if (entry.is_directory) {
        go_to = path;
      } else {
        name_ = path.string();
        if (ImGui::IsMouseDoubleClicked(0)) open(ctx, name_);
      }
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(entry.is_directory ? "click: look inside; double-click: open as a recording"
                                           : "click: pick; double-click: open");
  }
  ImGui::EndChild();
  if (!go_to.empty()) browse(go_to);
}

// Listing a directory is the one disk access on the UI thread: it happens
// only when the user changes directory, never per frame.
void SourcePanel::browse(const std::filesystem::path& dir) {
  std::error_code ec;
  std::vector<Entry> entries;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const bool is_dir = it->is_directory(ec);
    if (is_dir || isListedFile(it->path())) entries.push_back({it->path().filename().string(), is_dir});
  }
  if (ec) {
    browse_error_ = "cannot list " + dir.string() + ": " + ec.message();
    return;
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.is_directory != b.is_directory ? a.is_directory : a.name < b.name;
  });
  browse_dir_ = dir;
  entries_ = std::move(entries);
  browse_error_.clear();
}

void SourcePanel::open(UiContext& ctx, const std::string& name) {
  name_ = name;
  ctx.session.post(command::Open{name});
}

}  // namespace opensf::ui
