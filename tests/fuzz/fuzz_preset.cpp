// The preset loader: JSON text parsed and applied to a ParamSet, as
// loadPreset does with a file. A bad preset may only throw opensf::Error and
// must leave the parameters untouched.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/params/param_table.h"
#include "core/params/preset.h"
#include "core/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  opensf::ParamSet params;
  nlohmann::json preset;
  try {
    preset = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    return 0;  // loadPreset turns this into an Error naming the file
  }
  try {
    opensf::applyPreset(preset, params, "fuzz");
  } catch (const opensf::Error&) {
    // Nothing applied: every value must still be its default.
    opensf::ParamSet defaults;
    const opensf::ParamTable table(params), default_table(defaults);
    for (const auto& entry : table.entries())
      if (opensf::readRef(entry.ref) != default_table.get(entry.spec.key)) std::abort();
    return 0;
  }
  // What was applied must read back through a saved preset unchanged.
  opensf::ParamSet reloaded;
  opensf::applyPreset(opensf::presetToJson(params), reloaded, "round trip");
  const opensf::ParamTable table(params), reloaded_table(reloaded);
  for (const auto& entry : table.entries())
    if (opensf::readRef(entry.ref) != reloaded_table.get(entry.spec.key)) std::abort();
  return 0;
}
