#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "cli/cli_common.h"
#include "core/pipeline/pipeline.h"
#include "core/segmentation/segmenter.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"

namespace opensf::cli {

void addCommandSegment(CLI::App& app) {
  auto* cmd = app.add_subcommand("segment", "Segment the users of a source and write masks and user maps as PNGs");
  auto input = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto frames = std::make_shared<long long>(-1);
  auto options = std::make_shared<ParamOptions>();
  cmd->add_option("--input,-i", *input, "the source")->required();
  cmd->add_option("--out,-o", *out, "the folder for mask_NNNNNN.png (255 = tracked user), usermap_NNNNNN.png (user ids) and foreground_NNNNNN.png")
      ->required();
  cmd->add_option("--frames", *frames, "stop after this many frames (default: all)");
  options->addTo(*cmd);
  cmd->callback([input, out, frames, options] {
    const ParamSet params = options->resolve();
    const auto source = openSource(*input, params);
    std::error_code ec;
    std::filesystem::create_directories(*out, ec);
    if (!std::filesystem::is_directory(*out)) throw Error("cannot create the folder '" + *out + "'");
    Segmenter segmenter({params.background, params.segmentation});
    Frame frame;
    UserSegment segment;
    long long done = 0;
    char name[64];
    while ((*frames < 0 || done < *frames) && source->read(frame)) {
      CameraIntrinsics camera = source->info().intrinsics;
      if (frame.depth.cols != camera.width || frame.depth.rows != camera.height)
        camera = camera.scaled(frame.depth.cols, frame.depth.rows);
      segmenter.process(frame.depth, camera, segment);
      for (const char* kind : {"mask", "usermap", "foreground"}) {
        std::snprintf(name, sizeof name, "%s_%06lld.png", kind, static_cast<long long>(frame.index));
        const std::string path = (std::filesystem::path(*out) / name).string();
        const cv::Mat& image =
            kind[0] == 'm' ? segment.user_mask : kind[0] == 'u' ? segment.user_map : segment.foreground;
        if (image.empty() || !cv::imwrite(path, image)) throw Error("cannot write '" + path + "'");
      }
      std::printf("frame %6lld  users=%zu  tracked=%d  user=%d px  contours=%zu  floor=%s\n",
                  static_cast<long long>(frame.index), segment.users.size(), segment.user_id, segment.user_pixels,
                  segment.contours.size(), segment.floor.found ? "yes" : "no");
      ++done;
    }
  });
}

}  // namespace opensf::cli
