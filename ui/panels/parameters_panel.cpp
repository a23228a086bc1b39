#include "ui/panels/parameters_panel.h"

#include <algorithm>

#include <imgui_stdlib.h>

#include "core/session/session_command.h"

namespace opensf::ui {
namespace {

const ImVec4 kChangedColor(1.0f, 0.78f, 0.3f, 1.0f);

std::string displayLabel(const ParamSpec& spec) {
  return spec.unit.empty() ? spec.label : spec.label + " [" + spec.unit + "]";
}

void drawTooltip(const ParamSpec& spec, const ParamValue& default_value) {
  ImGui::BeginTooltip();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
  ImGui::TextUnformatted(spec.doc.c_str());
  ImGui::TextDisabled("%s   default %s%s", spec.key.c_str(), formatParamValue(default_value).c_str(),
                      spec.manual.empty() ? "" : ("   (2012: " + spec.manual + ")").c_str());
  if (!spec.implemented) ImGui::TextDisabled("Not yet used: its stage is not built yet.");
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

bool comboOfChoices(const std::vector<std::string>& choices, const std::string& current, std::string& picked) {
  bool changed = false;
  if (ImGui::BeginCombo("##v", current.c_str())) {
    for (const std::string& choice : choices) {
      const bool selected = choice == current;
      if (ImGui::Selectable(choice.c_str(), selected) && !selected) {
        picked = choice;
        changed = true;
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

}  // namespace

ParametersPanel::ParametersPanel()
    : Panel("Parameters", true), table_(edited_), defaults_table_(defaults_) {}

void ParametersPanel::refreshFromSession(UiContext& ctx) {
  // Not while a slider is held: the session's copy lags the drag by a frame.
  if (ctx.status.params_version == seen_version_ || ImGui::IsAnyItemActive()) return;
  edited_ = ctx.session.params();
  seen_version_ = ctx.status.params_version;
}

void ParametersPanel::drawContents(UiContext& ctx) {
  refreshFromSession(ctx);
  drawPresetControls(ctx);
  filter_.Draw("filter", ImGui::GetContentRegionAvail().x * 0.6f);
  ImGui::Separator();
  ImGui::BeginChild("##params");
  const auto& entries = table_.entries();
  for (std::size_t first = 0; first < entries.size();) {
    std::size_t end = first;
    while (end < entries.size() && entries[end].spec.group == entries[first].spec.group) ++end;
    drawGroup(ctx, first, end);
    first = end;
  }
  ImGui::EndChild();
}

void ParametersPanel::drawPresetControls(UiContext& ctx) {
  ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 110.0f));
  ImGui::InputText("##preset", &preset_path_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Preset file (JSON): only values that differ from the defaults");
  ImGui::SameLine();
  if (ImGui::Button("Load")) ctx.session.post(command::LoadPreset{preset_path_});
  ImGui::SameLine();
  if (ImGui::Button("Save")) ctx.session.post(command::SavePreset{preset_path_});
}

void ParametersPanel::drawGroup(UiContext& ctx, std::size_t first, std::size_t end) {
  const auto& entries = table_.entries();
  const auto& defaults = defaults_table_.entries();
  bool any_visible = false;
  bool any_changed = false;
  for (std::size_t i = first; i < end; ++i) {
    any_visible = any_visible || filter_.PassFilter(entries[i].spec.key.c_str()) ||
                  filter_.PassFilter(entries[i].spec.label.c_str());
    any_changed = any_changed || readRef(entries[i].ref) != readRef(defaults[i].ref);
  }
  if (!any_visible) return;
  const std::string& group = entries[first].spec.group;
  ImGui::PushID(group.c_str());
  if (any_changed) ImGui::PushStyleColor(ImGuiCol_Text, kChangedColor);
  const bool open = ImGui::CollapsingHeader(group.c_str(), ImGuiTreeNodeFlags_DefaultOpen);
  if (any_changed) ImGui::PopStyleColor();
  if (open) {
    if (any_changed && ImGui::SmallButton("Reset group")) {
      for (std::size_t i = first; i < end; ++i)
        if (readRef(entries[i].ref) != readRef(defaults[i].ref)) post(ctx, entries[i].spec.key, readRef(defaults[i].ref));
    }
    if (ImGui::BeginTable("##group", 3, ImGuiTableFlags_SizingStretchProp)) {
      ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthStretch, 0.56f);
      ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 0.44f);
      ImGui::TableSetupColumn("reset", ImGuiTableColumnFlags_WidthFixed);
      for (std::size_t i = first; i < end; ++i) {
        if (!filter_.PassFilter(entries[i].spec.key.c_str()) && !filter_.PassFilter(entries[i].spec.label.c_str()))
          continue;
        drawEntry(ctx, entries[i], readRef(defaults[i].ref));
      }
      ImGui::EndTable();
    }
  }
  ImGui::PopID();
}

void ParametersPanel::drawEntry(UiContext& ctx, const ParamEntry& entry, const ParamValue& default_value) {
  const ParamSpec& spec = entry.spec;
  const bool differs = readRef(entry.ref) != default_value;
  ImGui::PushID(spec.key.c_str());
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  const std::string label = displayLabel(spec);
  // Wrapped, so "(not yet used)" stays readable in a narrow column.
  // A changed value is highlighted even before its stage uses it.
  const bool coloured = !spec.implemented || differs;
  if (coloured)
    ImGui::PushStyleColor(ImGuiCol_Text, differs ? kChangedColor : ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%s%s", label.c_str(), spec.implemented ? "" : " (not yet used)");
  if (coloured) ImGui::PopStyleColor();
  if (ImGui::IsItemHovered()) drawTooltip(spec, default_value);

  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-FLT_MIN);
  if (drawWidget(entry)) post(ctx, spec.key, readRef(entry.ref));
  if (ImGui::IsItemHovered()) drawTooltip(spec, default_value);

  ImGui::TableNextColumn();
  ImGui::BeginDisabled(!differs);
  if (ImGui::SmallButton("reset")) post(ctx, spec.key, default_value);
  ImGui::EndDisabled();
  ImGui::PopID();
}

// The widget for the entry's type, editing edited_ in place; true on change.
bool ParametersPanel::drawWidget(const ParamEntry& entry) {
  const ParamSpec& spec = entry.spec;
  const ImGuiSliderFlags clamp = ImGuiSliderFlags_AlwaysClamp;
  if (double* const* d = std::get_if<double*>(&entry.ref)) {
    const ImGuiSliderFlags flags = clamp | (spec.log_scale ? ImGuiSliderFlags_Logarithmic : 0);
    return ImGui::SliderScalar("##v", ImGuiDataType_Double, *d, &spec.min, &spec.max, "%.4g", flags);
  }
  if (int* const* i = std::get_if<int*>(&entry.ref)) {
    if (!spec.choices.empty()) {
      std::string picked;
      if (!comboOfChoices(spec.choices, std::to_string(**i), picked)) return false;
      **i = std::stoi(picked);
      return true;
    }
    return ImGui::SliderInt("##v", *i, static_cast<int>(spec.min), static_cast<int>(spec.max), "%d", clamp);
  }
  if (bool* const* b = std::get_if<bool*>(&entry.ref)) return ImGui::Checkbox("##v", *b);
  if (std::string* const* s = std::get_if<std::string*>(&entry.ref)) {
    std::string picked;
    if (!comboOfChoices(spec.choices, **s, picked)) return false;
    **s = picked;
    return true;
  }
  Size2* size = std::get<Size2*>(entry.ref);
  return ImGui::SliderInt2("##v", &size->width, static_cast<int>(spec.min), static_cast<int>(spec.max), "%d", clamp);
}

void ParametersPanel::post(UiContext& ctx, const std::string& key, const ParamValue& value) {
  table_.set(key, value);  // show it at once; the session checks it again
  ctx.session.post(command::SetParam{key, value});
}

}  // namespace opensf::ui
