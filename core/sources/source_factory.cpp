#include "core/sources/source_factory.h"

#include <filesystem>

#include "core/sources/freenect_source.h"
#include "core/sources/openni_source.h"
#include "core/sources/recording_source.h"
#include "core/sources/live_source.h"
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

// What follows "kind:" in a source name ("" for the bare kind).
std::string argumentOf(const std::string& name, const std::string& kind) {
  return name.size() > kind.size() ? name.substr(kind.size() + 1) : std::string();
}

}  // namespace

const std::vector<SourceKind>& sourceKinds() {
  static const std::vector<SourceKind> kinds = {
      {"FOLDER", "a recording folder (recording.json + PNGs, or plain 16-bit depth PNGs in mm)"},
      {"FILE.png", "one 16-bit depth PNG (mm) as a one-frame recording"},
      {"FILE.oni", "an OpenNI2 recording"},
      {"openni[:INDEX|URI]", "a live OpenNI2 device (the first, by index, or by URI; openni:Dummy is OpenNI2's test device)"},
      {"freenect[:INDEX]", "a live Kinect v1 through libfreenect"},
      {"synthetic[:CLIP]", "the built-in synthetic scene (default clip: demo; CLIP may be a .json file)"},
      {"live:SOURCE", "SOURCE as an endless live camera at its frame rate (soak runs, the live code paths)"},
      {"unplug:N:SOURCE", "SOURCE as a live camera unplugged after N frames (a fault, for tests)"},
  };
  return kinds;
}

std::unique_ptr<Source> openSource(const std::string& name, const ParamSet& params) {
  if (name.empty()) throw Error("no source named (expected a folder, FILE.oni, openni, freenect or synthetic)");
  if (isKind(name, "synthetic")) return openSyntheticSource(name, params.synthetic);
  if (isKind(name, "live")) return std::make_unique<LiveSource>(openSource(argumentOf(name, "live"), params), name);
  if (isKind(name, "unplug")) {
    const std::string rest = argumentOf(name, "unplug");
    const auto colon = rest.find(':');
    const std::string count = rest.substr(0, colon);
    if (colon == std::string::npos || count.empty() || count.size() > 9 ||
        count.find_first_not_of("0123456789") != std::string::npos)
      throw Error("source '" + name + "': expected unplug:N:SOURCE with N a number of frames (unplug:30:synthetic)");
    return std::make_unique<LiveSource>(openSource(rest.substr(colon + 1), params), name, std::stoll(count));
  }
  if (isKind(name, "openni")) return std::make_unique<OpenNIDeviceSource>(argumentOf(name, "openni"), params.openni);
  if (isKind(name, "freenect")) {
    const std::string index = argumentOf(name, "freenect");
    if (!index.empty() && index.find_first_not_of("0123456789") != std::string::npos)
      throw Error("source '" + name + "': the Kinect index must be a number (freenect:0)");
    return std::make_unique<FreenectSource>(index.empty() ? 0 : std::stoi(index), params.freenect);
  }
  const std::filesystem::path path(name);
  if (path.extension() == ".oni") return std::make_unique<OniFileSource>(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec) || path.extension() == ".png")
    return std::make_unique<RecordingSource>(path);
  if (std::filesystem::exists(path, ec))
    throw Error("source '" + name + "' is a file; expected a recording folder, a depth .png or a .oni file");
  throw Error("source '" + name + "' does not exist (expected a recording folder, FILE.oni, openni[:URI], "
              "freenect[:INDEX] or synthetic[:CLIP])");
}

}  // namespace opensf
