#include "core/params/preset.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/params/param_table.h"
#include "core/util/error.h"
#include "core/util/file_util.h"

namespace opensf {
namespace {

constexpr const char* kFormat = "opensf-preset";
constexpr int kVersion = 1;

nlohmann::json toJson(const ParamValue& value) {
  return std::visit(
      [&](const auto& v) -> nlohmann::json {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, Size2>) return formatParamValue(value);
        else return v;
      },
      value);
}

// The JSON value as the spec's type, or a message saying why not.
ParamValue fromJson(const ParamSpec& spec, const nlohmann::json& j) {
  const auto mismatch = [&](const char* expected) -> ParamValue {
    throw Error("parameter " + spec.key + ": expected " + expected + ", got " + j.dump());
  };
  switch (spec.type) {
    case ParamType::Float:
      if (!j.is_number()) return mismatch("a number");
      return j.get<double>();
    case ParamType::Int:
      if (!j.is_number_integer()) return mismatch("a whole number");
      if (j.get<long long>() < -2147483647LL || j.get<long long>() > 2147483647LL)
        return mismatch("a whole number in range");
      return j.get<int>();
    case ParamType::Bool:
      if (!j.is_boolean()) return mismatch("true or false");
      return j.get<bool>();
    case ParamType::Enum:
      if (!j.is_string()) return mismatch("a name (string)");
      return j.get<std::string>();
    case ParamType::Size:
      if (j.is_string()) return parseParamValue(spec, j.get<std::string>());
      if (j.is_array() && j.size() == 2 && j[0].is_number_integer() && j[1].is_number_integer())
        return Size2{j[0].get<int>(), j[1].get<int>()};
      return mismatch("a size \"WxH\" or [W, H]");
  }
  return mismatch("a value");
}

}  // namespace

nlohmann::json presetToJson(ParamSet& params) {
  ParamSet defaults;
  const ParamTable defaultTable(defaults);
  const ParamTable table(params);
  nlohmann::json values = nlohmann::json::object();
  for (const auto& entry : table.entries()) {
    const ParamValue value = readRef(entry.ref);
    if (value != defaultTable.get(entry.spec.key)) values[entry.spec.key] = toJson(value);
  }
  return {{"format", kFormat}, {"version", kVersion}, {"params", values}};
}

void applyPreset(const nlohmann::json& preset, ParamSet& params, const std::string& origin) {
  if (!preset.is_object()) throw Error(origin + ": a preset is a JSON object");
  if (preset.contains("format") && preset["format"] != kFormat)
    throw Error(origin + ": field 'format' is " + preset["format"].dump() + ", expected \"" +
                kFormat + "\"");
  if (preset.contains("version") &&
      (!preset["version"].is_number_integer() || preset["version"].get<long long>() > kVersion))
    throw Error(origin + ": field 'version' is " + preset["version"].dump() +
                ", this build reads version " + std::to_string(kVersion));
  if (!preset.contains("params") || !preset["params"].is_object())
    throw Error(origin + ": field 'params' (an object of key: value) is missing");

  ParamSet trial = params;
  ParamTable table(trial);
  std::vector<std::string> problems;
  for (const auto& [key, value] : preset["params"].items()) {
    try {
      const auto& entry = table.at(key);
      table.set(key, fromJson(entry.spec, value));
    } catch (const Error& e) {
      problems.push_back(e.what());
    }
  }
  if (!problems.empty()) {
    std::string message = origin + ": nothing applied; ";
    for (std::size_t i = 0; i < problems.size(); ++i) message += (i ? "; " : "") + problems[i];
    throw Error(message);
  }
  params = trial;
}

void savePreset(const std::filesystem::path& file, ParamSet& params) {
  writeFileAtomically(file, presetToJson(params).dump(2) + "\n");
}

void applyPresetText(std::string_view text, ParamSet& params, const std::string& origin) {
  nlohmann::json preset;
  try {
    preset = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number like 1E999
    throw Error(origin + " is not valid JSON: " + e.what());
  }
  applyPreset(preset, params, origin);
}

void loadPreset(const std::filesystem::path& file, ParamSet& params) {
  applyPresetText(readTextFile(file, "preset"), params, "preset " + file.string());
}

}  // namespace opensf
