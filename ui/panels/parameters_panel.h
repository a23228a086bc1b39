#pragma once
// Every parameter of the registry, grouped by stage: a slider, checkbox or
// combo by type, its unit, the doc as tooltip, values that differ from the
// defaults highlighted, reset per parameter and per group, presets. Edits go
// to the session as commands; the panel shows the session's values.
#include <cstdint>
#include <string>

#include "core/params/param_table.h"
#include "core/pipeline/param_set.h"
#include "ui/panel.h"

namespace opensf::ui {

class ParametersPanel final : public Panel {
 public:
  ParametersPanel();

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  void refreshFromSession(UiContext& ctx);
  void drawPresetControls(UiContext& ctx);
  void drawGroup(UiContext& ctx, std::size_t first, std::size_t end);
  void drawEntry(UiContext& ctx, const ParamEntry& entry, const ParamValue& default_value);
  bool drawWidget(const ParamEntry& entry);
  void post(UiContext& ctx, const std::string& key, const ParamValue& value);

  ParamSet edited_;  // the values on show; table_ points into it
  ParamTable table_;
  ParamSet defaults_;
  ParamTable defaults_table_;
  std::uint64_t seen_version_ = ~std::uint64_t{0};
  ImGuiTextFilter filter_;
  std::string preset_path_ = "preset.json";
};

}  // namespace opensf::ui
