#include <cstdio>
#include <fstream>

#include "cli/cli_common.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"

namespace opensf::cli {

void addCommandFeatures(CLI::App& app) {
  auto* cmd = app.add_subcommand("features", "Track feature points on a source and write them as CSV");
  auto input = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto frames = std::make_shared<long long>(-1);
  auto options = std::make_shared<ParamOptions>();
  cmd->add_option("--input,-i", *input, "the source")->required();
  cmd->add_option("--out,-o", *out, "the CSV file to write")->required();
  cmd->add_option("--frames", *frames, "stop after this many frames (default: all)");
  options->addTo(*cmd);
  cmd->callback([input, out, frames, options] {
    const ParamSet params = options->resolve();
    const auto source = openSource(*input, params);
    std::ofstream csv(*out);
    if (!csv) throw Error("cannot write '" + *out + "': check the folder exists and is writable");
    csv << "frame,track_id,x_px,y_px,X_m,Y_m,Z_m,geodesic_m,state,label\n";
    long long rows = 0;
    char line[256];
    const long long done = trackFrames(*source, params, *frames, [&](const FrameResult& result) {
      for (const Track& t : result.tracks) {
        std::snprintf(line, sizeof line, "%lld,%d,%.2f,%.2f,%.4f,%.4f,%.4f,%.4f,%s,\n",
                      static_cast<long long>(result.index), t.id, t.pixel.x, t.pixel.y, t.position.x(),
                      t.position.y(), t.position.z(), t.geodesic,
                      t.state == TrackState::Measured ? "measured" : "extrapolated");
        csv << line;
        ++rows;
      }
    });
    csv.flush();
    if (!csv) throw Error("writing '" + *out + "' failed (disk full?)");
    std::printf("%lld frames, %lld feature rows written to %s\n", done, rows, out->c_str());
  });
}

}  // namespace opensf::cli
