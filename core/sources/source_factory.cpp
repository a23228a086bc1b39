#include "core/sources/source_factory.h"

#include <filesystem>

#include "core/sources/recording_source.h"
#include "core/synthetic/synthetic_source.h"
#include "core/util/error.h"

namespace opensf {
namespace {

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

bool isKind(const std::string& name, const std::string& kind) {
  return name == kind || startsWith(name, kind + ":");
}

[[noreturn]] void notBuilt(const std::string& name, const std::string& what) {
  throw Error("source '" + name + "': " + what + " input is not built yet in this version");
}

}  // namespace

const std::vector<SourceKind>& sourceKinds() {
  static const std::vector<SourceKind> kinds = {
      {"FOLDER", "a recording folder (recording.json + PNGs, or plain 16-bit depth PNGs in mm)", true},
      {"FILE.png", "one 16-bit depth PNG (mm) as a one-frame recording", true},
      {"FILE.oni", "an OpenNI2 recording", false},
      {"openni[:URI]", "a live OpenNI2 device (first one, or by URI)", false},
      {"freenect[:INDEX]", "a live Kinect v1 through libfreenect", false},
      {"synthetic[:CLIP]", "the built-in synthetic scene (default clip: demo; CLIP may be a .json file)", true},
  };
  return kinds;
}

std::unique_ptr<Source> openSource(const std::string& name) { return openSource(name, ParamSet{}); }

std::unique_ptr<Source> openSource(const std::string& name, const ParamSet& params) {
  if (name.empty()) throw Error("no source named (expected a folder, FILE.oni, openni, freenect or synthetic)");
  if (isKind(name, "synthetic")) return openSyntheticSource(name, params.synthetic);
  if (isKind(name, "openni")) notBuilt(name, "OpenNI2 device");
  if (isKind(name, "freenect")) notBuilt(name, "libfreenect (Kinect v1)");
  const std::filesystem::path path(name);
  if (path.extension() == ".oni") notBuilt(name, ".oni playback");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec) || path.extension() == ".png")
    return std::make_unique<RecordingSource>(path);
  if (std::filesystem::exists(path, ec))
    throw Error("source '" + name + "' is a file; expected a recording folder, a depth .png or a .oni file");
  throw Error("source '" + name + "' does not exist (expected a recording folder, FILE.oni, openni[:URI], "
              "freenect[:INDEX] or synthetic[:CLIP])");
}

}  // namespace opensf
