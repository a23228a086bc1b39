#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "core/sources/source_factory.h"
#include "core/synthetic/motion_clip.h"

namespace opensf::cli {

void addCommandInfo(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Describe a source: kind, size, frames, fps, intrinsics, ground truth");
  auto name = std::make_shared<std::string>();
  auto options = std::make_shared<ParamOptions>();
  auto format = std::make_shared<std::string>("text");
  cmd->add_option("source", *name, "folder, FILE.oni, openni[:URI], freenect[:INDEX], synthetic[:CLIP]")
      ->required();
  cmd->add_option("--format", *format, "text or json")->check(CLI::IsMember({"text", "json"}));
  options->addTo(*cmd);
  cmd->callback([name, format, options] {
    const auto source = openSource(*name, options->resolve());
    const bool synthetic = source->info().kind == "synthetic";
    const SourceInfo& i = source->info();
    const auto& c = i.intrinsics;
    if (*format == "json") {
      nlohmann::json j = {{"kind", i.kind}, {"name", i.name}, {"description", i.description},
                          {"width", c.width}, {"height", c.height}, {"fps", i.fps},
                          {"frame_count", i.frame_count}, {"has_color", i.has_color},
                          {"has_ground_truth", i.has_truth},
                          {"intrinsics", {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}}},
                          {"notes", i.notes}};
      if (synthetic) {
        j["clips"] = nlohmann::json::array();
        for (const auto& clip : syntheticClips())
          j["clips"].push_back({{"name", clip.name}, {"frame_count", clip.frame_count}, {"fps", clip.fps},
                                {"description", clip.description}});
      }
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << "source:       " << i.name << "\n"
              << "kind:         " << i.kind << " (" << i.description << ")\n"
              << "size:         " << c.width << "x" << c.height << "\n"
              << "frames:       " << (i.frame_count < 0 ? std::string("live") : std::to_string(i.frame_count)) << "\n"
              << "fps:          " << i.fps << "\n"
              << "intrinsics:   fx=" << c.fx << " fy=" << c.fy << " cx=" << c.cx << " cy=" << c.cy << "\n"
              << "colour:       " << (i.has_color ? "yes" : "no") << "\n"
              << "ground truth: " << (i.has_truth ? "yes" : "no") << "\n";
    for (const auto& n : i.notes) std::cout << "note:         " << n << "\n";
    if (synthetic) {
      std::cout << "clips (synthetic:CLIP, or synthetic:/path/to/clip.json):\n";
      for (const auto& clip : syntheticClips()) {
        std::printf("  %-14s %5lld frames  %6.1f s  %s\n", clip.name.c_str(), static_cast<long long>(clip.frame_count),
                    static_cast<double>(clip.frame_count - 1) / clip.fps, clip.description.c_str());
      }
    }
  });
}

}  // namespace opensf::cli
