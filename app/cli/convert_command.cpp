#include <iostream>

#include "cli/cli_common.h"
#include "core/io/recording.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"

namespace opensf::cli {

void addCommandConvert(CLI::App& app) {
  auto* cmd = app.add_subcommand("convert", "Write a source as a recording folder in the project's format");
  auto name = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto frames = std::make_shared<long long>(-1);
  auto options = std::make_shared<ParamOptions>();
  cmd->add_option("source", *name, "the source to convert")->required();
  cmd->add_option("--out", *out, "the new recording folder (must not exist or be empty)")->required();
  cmd->add_option("--frames", *frames, "at most this many frames (default: all)");
  options->addTo(*cmd);
  cmd->callback([name, out, frames, options] {
    const auto source = openSource(*name, options->resolve());
    const SourceInfo& info = source->info();
    if (info.frame_count < 0 && *frames < 0)
      throw Error("source '" + *name + "' is live: say how many frames to convert with --frames");
    RecordingHeader header{info.name, info.intrinsics, info.fps, nullptr};
    RecordingWriter writer(*out, header);
    Frame frame;
    while ((*frames < 0 || writer.framesWritten() < *frames) && source->read(frame)) writer.write(frame);
    writer.close();
    std::cout << "wrote " << writer.framesWritten() << " frames to " << *out << "\n";
  });
}

}  // namespace opensf::cli
