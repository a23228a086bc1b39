#pragma once
// What the subcommands share: the --preset/--set options and opening a source.
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/pipeline/param_set.h"
#include "core/sources/source.h"

namespace opensf::cli {

struct ParamOptions {
  std::string preset_file;
  std::vector<std::string> settings;  // key=value
  void addTo(CLI::App& command);
  // Defaults, then the preset, then each --set in order; throws Error.
  ParamSet resolve() const;
};

void addCommandParams(CLI::App& app);
void addCommandInfo(CLI::App& app);
void addCommandConvert(CLI::App& app);
void addCommandTrack(CLI::App& app);
void addCommandRecord(CLI::App& app);
void addCommandDevices(CLI::App& app);
void addCommandFeatures(CLI::App& app);
void addCommandSegment(CLI::App& app);

}  // namespace opensf::cli
