#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "core/params/preset.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"

namespace opensf::cli {
namespace {

// One line per frame on stdout: what was found and where the end effectors are.
void printSummary(const FrameResult& r) {
  std::printf("frame %6lld  t=%8.3f s  user=%6d px  features=%2zu  tracks=%2zu", static_cast<long long>(r.index),
              r.timestamp, r.segment.user_pixels, r.features.points.size(), r.tracks.size());
  if (r.skeleton.fitted) {
    int tracked = 0;
    for (const auto& j : r.skeleton.joints) tracked += j.state == JointState::Tracked;
    std::printf("  joints=%d/%zu tracked", tracked, r.skeleton.joints.size());
    for (const char* name : {"head", "left_hand", "right_hand"})
      if (const SkeletonJoint* j = r.skeleton.find(name); j && j->state != JointState::NotTracked)
        std::printf("  %s=(%.2f %.2f %.2f)", name, j->position.x(), j->position.y(), j->position.z());
  } else {
    std::printf("  no skeleton");
  }
  std::printf("  %.2f ms\n", r.times.total_ms);
}

class JointWriter {
 public:
  JointWriter(const std::string& path, const std::string& source, ParamSet params) : path_(path) {
    json_ = path.ends_with(".json");
    if (!json_ && !path.ends_with(".csv"))
      throw Error("--out '" + path + "': expected a .csv or .json file name");
    file_.open(path);
    if (!file_) throw Error("cannot write '" + path + "': check the folder exists and is writable");
    if (json_) {
      doc_ = {{"source", source}, {"skeleton", params.fitting.skeleton},
              {"parameters", presetToJson(params)}, {"frames", nlohmann::json::array()}};
    } else {
      file_ << "frame,joint,x_px,y_px,X_m,Y_m,Z_m,confidence,state\n";
    }
  }

  void add(const FrameResult& r) {
    if (json_) {
      nlohmann::json joints = nlohmann::json::array();
      for (const auto& j : r.skeleton.joints)
        joints.push_back({{"joint", j.name}, {"x_px", round(j.pixel.x, 100)}, {"y_px", round(j.pixel.y, 100)},
                          {"X_m", round(j.position.x(), 1e4)}, {"Y_m", round(j.position.y(), 1e4)},
                          {"Z_m", round(j.position.z(), 1e4)}, {"confidence", round(j.confidence, 1e3)},
                          {"state", jointStateName(j.state)}});
      doc_["frames"].push_back({{"frame", r.index}, {"timestamp", r.timestamp}, {"fitted", r.skeleton.fitted},
                                {"joints", std::move(joints)}});
      return;
    }
    if (!r.skeleton.fitted) return;
    char line[256];
    for (const auto& j : r.skeleton.joints) {
      std::snprintf(line, sizeof line, "%lld,%.*s,%.2f,%.2f,%.4f,%.4f,%.4f,%.3f,%.*s\n",
                    static_cast<long long>(r.index), static_cast<int>(j.name.size()), j.name.data(), j.pixel.x,
                    j.pixel.y, j.position.x(), j.position.y(), j.position.z(), j.confidence,
                    static_cast<int>(jointStateName(j.state).size()), jointStateName(j.state).data());
      file_ << line;
    }
  }

  void finish() {
    if (json_) file_ << doc_.dump(1) << "\n";
    file_.flush();
    if (!file_) throw Error("writing '" + path_ + "' failed (disk full?)");
  }

 private:
  // Printed with fixed decimals in CSV; the JSON gets the same rounding.
  static double round(double v, double scale) { return std::round(v * scale) / scale; }

  std::string path_;
  bool json_ = false;
  std::ofstream file_;
  nlohmann::json doc_;
};

}  // namespace

void addCommandTrack(CLI::App& app) {
  auto* cmd = app.add_subcommand("track", "Run the tracker on a source; print per-frame results or write the joints");
  auto input = std::make_shared<std::string>("synthetic:demo");
  auto frames = std::make_shared<long long>(-1);
  auto out = std::make_shared<std::string>();
  auto skeleton = std::make_shared<std::string>();
  auto options = std::make_shared<ParamOptions>();
  cmd->add_option("--input,-i", *input, "the source (default: synthetic:demo)");
  cmd->add_option("--frames", *frames, "stop after this many frames (default: all)");
  cmd->add_option("--skeleton", *skeleton, "upper, lower, full, simple or manipulator (sets fitting.skeleton)");
  cmd->add_option("--out,-o", *out, "write every frame's joints to FILE.csv or FILE.json");
  options->addTo(*cmd);
  cmd->callback([input, frames, out, skeleton, options] {
    ParamSet params = options->resolve();
    if (!skeleton->empty()) applySkeletonOption(*skeleton, params);
    const auto source = openSource(*input, params);
    if (out->empty()) {
      trackFrames(*source, params, *frames, printSummary);
      return;
    }
    JointWriter writer(*out, *input, params);
    const long long done = trackFrames(*source, params, *frames, [&](const FrameResult& r) { writer.add(r); });
    writer.finish();
    std::printf("%lld frames tracked, joints written to %s\n", done, out->c_str());
  });
}

}  // namespace opensf::cli
