// The preset loader: JSON text applied to a ParamSet through
// applyPresetText, what loadPreset does with a file's content. A bad preset
// may only throw opensf::Error and must leave the parameters untouched.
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
  try {
    opensf::applyPresetText(text, params, "fuzz");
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
