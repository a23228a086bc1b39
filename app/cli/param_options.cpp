// --preset and --set, in a file of their own so the fuzz build
// (tests/fuzz) can take them without the rest of the CLI.
#include "cli/cli_common.h"
#include "core/params/param_table.h"
#include "core/params/preset.h"

namespace opensf::cli {

void ParamOptions::addTo(CLI::App& command) {
  command.add_option("--preset", preset_file, "JSON preset of parameter values");
  command.add_option("--set", settings, "Set a parameter: key=value (repeatable; see opensf params)")
      ->take_all()
      ->allow_extra_args(false);
}

ParamSet ParamOptions::resolve() const {
  ParamSet params;
  if (!preset_file.empty()) loadPreset(preset_file, params);
  ParamTable table(params);
  for (const auto& s : settings) table.setFromText(s);
  return params;
}

}  // namespace opensf::cli
