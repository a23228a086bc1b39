#include <cstdio>
#include <iostream>

#include "cli/cli_common.h"
#include "core/sources/source_factory.h"

namespace opensf::cli {

void addCommandTrack(CLI::App& app) {
  auto* cmd = app.add_subcommand("track", "Run the tracker on a source and print per-frame results");
  auto input = std::make_shared<std::string>("synthetic:demo");
  auto frames = std::make_shared<long long>(-1);
  auto options = std::make_shared<ParamOptions>();
  cmd->add_option("--input,-i", *input, "the source (default: synthetic:demo)");
  cmd->add_option("--frames", *frames, "stop after this many frames (default: all)");
  options->addTo(*cmd);
  cmd->callback([input, frames, options] {
    const ParamSet params = options->resolve();
    const auto source = openSource(*input, params);
    trackFrames(*source, params, *frames, [](const FrameResult& result) {
      std::printf("frame %6lld  t=%8.3f s  valid=%6d px  user=%6d px  features=%2zu  tracks=%2zu  total=%.3f ms\n",
                  static_cast<long long>(result.index), result.timestamp, result.valid_pixels,
                  result.segment.user_pixels, result.features.points.size(), result.tracks.size(),
                  result.times.total_ms);
    });
  });
}

}  // namespace opensf::cli
