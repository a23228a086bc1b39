#pragma once
// What the subcommands share: the --preset/--set options and opening a source.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/pipeline/frame_result.h"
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

// --skeleton NAME: fitting.skeleton, checked like --set.
void applySkeletonOption(const std::string& skeleton, ParamSet& params);

// Tracks `source` frame by frame (at most `frames`, -1 for all), reading the
// next frame on the capture thread; a recording is tracked as fast as
// possible, every frame. Returns the number of frames tracked.
long long trackFrames(Source& source, const ParamSet& params, long long frames,
                      const std::function<void(const FrameResult&)>& each);

void addCommandParams(CLI::App& app);
void addCommandInfo(CLI::App& app);
void addCommandConvert(CLI::App& app);
void addCommandTrack(CLI::App& app);
void addCommandRecord(CLI::App& app);
void addCommandDevices(CLI::App& app);
void addCommandFeatures(CLI::App& app);
void addCommandSegment(CLI::App& app);
void addCommandEval(CLI::App& app);
void addCommandBench(CLI::App& app);

}  // namespace opensf::cli
