#pragma once
// Presets: a JSON file of parameter values, keyed like --set. Saving writes
// only the values that differ from the defaults; loading checks everything
// first and applies nothing from a bad file, naming every problem.
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "core/pipeline/param_set.h"

namespace opensf {

nlohmann::json presetToJson(ParamSet& params);
// Applies `preset` to `params` only if every entry is valid; otherwise throws
// Error listing each unknown key, type mismatch and out-of-range value.
// `origin` names the file (or "preset") in the message.
void applyPreset(const nlohmann::json& preset, ParamSet& params, const std::string& origin);

// JSON text, as loadPreset reads it from a file (exposed for the fuzzer).
void applyPresetText(std::string_view text, ParamSet& params, const std::string& origin);

void savePreset(const std::filesystem::path& file, ParamSet& params);
void loadPreset(const std::filesystem::path& file, ParamSet& params);

}  // namespace opensf
