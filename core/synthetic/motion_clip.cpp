#include "core/synthetic/motion_clip.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "core/synthetic/embedded_motions.h"
#include "core/util/error.h"
#include "core/util/file_util.h"

namespace opensf {
namespace {

using nlohmann::json;

// A walk cycle (two steps) is this long; the legs swing once per step.
constexpr double kStrideLength = 1.3;
// The walk cycle fades in and out over this distance, so starting and
// stopping do not snap the legs.
constexpr double kGaitFade = 0.35;

[[noreturn]] void fail(const std::string& origin, const std::string& field, const std::string& what) {
  throw Error("motion clip " + origin + ": " + field + ": " + what);
}

double number(const json& j, const std::string& origin, const std::string& field, double min, double max) {
  if (!j.is_number()) fail(origin, field, "expected a number, got " + std::string(j.type_name()));
  const double value = j.get<double>();
  if (!(value >= min && value <= max))
    fail(origin, field, "value " + j.dump() + " is out of range [" + json(min).dump() + ", " + json(max).dump() + "]");
  return value;
}

void checkKnownMembers(const json& object, const std::string& origin, const std::string& where,
                       std::initializer_list<std::string_view> known) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string list;
      for (auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      fail(origin, where + key, "unknown field (expected one of: " + list + ")");
    }
  }
}

void applyPose(const json& pose, const std::string& origin, const std::string& where, BodyPose& out) {
  if (!pose.is_object()) fail(origin, where, "expected an object of pose fields");
  for (const auto& [key, value] : pose.items()) {
    const int field = findPoseField(key);
    if (field < 0) {
      std::string list;
      for (int i = 0; i < kPoseFieldCount; ++i) list += (i ? ", " : "") + std::string(poseFieldName(PoseField(i)));
      fail(origin, where + "." + key, "unknown pose field (expected one of: " + list + ")");
    }
    const bool is_position = field == static_cast<int>(PoseField::X) || field == static_cast<int>(PoseField::Z);
    out.values[field] = is_position ? number(value, origin, where + "." + key, -20, 20)
                                    : number(value, origin, where + "." + key, -1080, 1080);
  }
}

double smoothstep(double u) { return u * u * (3 - 2 * u); }

// Adds the walk cycle for `distance` metres into a segment `length` long.
void addWalkCycle(double distance, double length, BodyPose& p) {
  const double envelope = std::clamp(std::min(distance, length - distance) / kGaitFade, 0.0, 1.0);
  const double phase = 2 * std::numbers::pi * distance / kStrideLength;
  const double swing = std::sin(phase) * envelope;
  const double right_lift = std::pow(std::max(0.0, std::cos(phase)), 2) * envelope;
  const double left_lift = std::pow(std::max(0.0, -std::cos(phase)), 2) * envelope;
  p[PoseField::RightHipFlex] += 20 * swing;
  p[PoseField::LeftHipFlex] -= 20 * swing;
  p[PoseField::RightKnee] += 40 * right_lift + 5 * envelope;
  p[PoseField::LeftKnee] += 40 * left_lift + 5 * envelope;
  // Arms swing against the legs.
  p[PoseField::RightShoulderFlex] -= 16 * swing;
  p[PoseField::LeftShoulderFlex] += 16 * swing;
  p[PoseField::RightElbow] += 12 * envelope;
  p[PoseField::LeftElbow] += 12 * envelope;
}

// Prepends the standard entrance: standing out of view at the left, walking
// in sideways, turning to face the camera.
double addEntry(const json& entry, const std::string& origin, MotionClip& clip) {
  if (!entry.is_object()) fail(origin, "entry", "expected an object (e.g. {\"x\": 0, \"z\": 2.5})");
  checkKnownMembers(entry, origin, "entry.", {"x", "z", "from_x", "speed"});
  const double x = entry.contains("x") ? number(entry["x"], origin, "entry.x", -3, 3) : 0.0;
  const double z = entry.contains("z") ? number(entry["z"], origin, "entry.z", 0.8, 4.0) : 2.9;
  const double from_x = entry.contains("from_x") ? number(entry["from_x"], origin, "entry.from_x", -6, 6) : -2.6;
  const double speed = entry.contains("speed") ? number(entry["speed"], origin, "entry.speed", 0.2, 3) : 1.1;
  BodyPose pose = standingPose();
  pose[PoseField::X] = from_x;
  pose[PoseField::Z] = z;
  pose[PoseField::Yaw] = x >= from_x ? 90 : -90;
  clip.keys.push_back({0.0, pose, Gait::None});
  clip.keys.push_back({0.3, pose, Gait::None});
  pose[PoseField::X] = x;
  const double arrive = 0.3 + std::abs(x - from_x) / speed;
  clip.keys.push_back({arrive, pose, Gait::Walk});
  pose[PoseField::Yaw] = 0;
  clip.keys.push_back({arrive + 0.7, pose, Gait::None});
  return arrive + 0.7;
}

MotionClip parseClipJson(const json& root, const std::string& origin, const std::string& default_name) {
  if (!root.is_object()) fail(origin, "(top level)", "expected a JSON object");
  checkKnownMembers(root, origin, "", {"name", "description", "fps", "entry", "keys", "hold"});
  MotionClip clip;
  clip.origin = origin;
  clip.name = default_name;
  if (root.contains("name")) {
    if (!root["name"].is_string() || root["name"].get<std::string>().empty())
      fail(origin, "name", "expected a non-empty string");
    clip.name = root["name"].get<std::string>();
  }
  if (root.contains("description")) {
    if (!root["description"].is_string()) fail(origin, "description", "expected a string");
    clip.description = root["description"].get<std::string>();
  }
  if (root.contains("fps")) clip.fps = number(root["fps"], origin, "fps", 1, 120);
  double time = 0;
  if (root.contains("entry")) time = clip.entry_end = addEntry(root["entry"], origin, clip);
  if (!root.contains("keys")) fail(origin, "keys", "missing (an array of {\"dt\": seconds, \"pose\": {...}})");
  const json& keys = root["keys"];
  if (!keys.is_array() || (keys.empty() && clip.keys.empty()))
    fail(origin, "keys", "expected a non-empty array of {\"dt\": seconds, \"pose\": {...}}");
  BodyPose pose = clip.keys.empty() ? standingPose() : clip.keys.back().pose;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string where = "keys[" + std::to_string(i) + "]";
    const json& key = keys[i];
    if (!key.is_object()) fail(origin, where, "expected an object {\"dt\": seconds, \"pose\": {...}}");
    checkKnownMembers(key, origin, where + ".", {"dt", "pose", "gait"});
    if (!key.contains("dt")) fail(origin, where + ".dt", "missing (seconds since the previous key)");
    const double dt = number(key["dt"], origin, where + ".dt", 0, 600);
    if (dt == 0 && !clip.keys.empty()) fail(origin, where + ".dt", "must be > 0 after the first key");
    Gait gait = Gait::None;
    if (key.contains("gait")) {
      const json& g = key["gait"];
      if (!g.is_string() || (g != "walk" && g != "none")) fail(origin, where + ".gait", "expected \"walk\" or \"none\"");
      gait = g == "walk" ? Gait::Walk : Gait::None;
    }
    if (key.contains("pose")) applyPose(key["pose"], origin, where + ".pose", pose);
    time += dt;
    clip.keys.push_back({time, pose, gait});
  }
  double hold = 0;
  if (root.contains("hold")) hold = number(root["hold"], origin, "hold", 0, 600);
  clip.duration = clip.keys.back().time + hold;
  return clip;
}

std::vector<MotionClip> loadBuiltinClips() {
  std::vector<MotionClip> clips;
  for (std::size_t i = 0; i < kEmbeddedMotionCount; ++i) {
    const std::string file = kEmbeddedMotions[i].name;
    const std::string stem = std::filesystem::path(file).stem().string();
    clips.push_back(parseMotionClip(kEmbeddedMotions[i].text, "assets/motions/" + file));
    clips.back().origin = "built-in";
    if (clips.back().name != stem)
      throw Error("motion clip assets/motions/" + file + ": name: '" + clips.back().name +
                  "' must match the file name");
  }
  std::sort(clips.begin(), clips.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return clips;
}

MotionClip makeSecondPersonClip() {
  MotionClip clip;
  clip.name = "second_person";
  clip.origin = "built-in";
  BodyPose pose = standingPose();
  pose[PoseField::X] = -2.9;
  pose[PoseField::Z] = 3.5;
  pose[PoseField::Yaw] = 90;
  clip.keys.push_back({0.0, pose, Gait::None});
  clip.keys.push_back({2.5, pose, Gait::None});
  pose[PoseField::X] = 0.1;
  clip.keys.push_back({5.5, pose, Gait::Walk});
  pose[PoseField::Yaw] = 0;
  clip.keys.push_back({6.3, pose, Gait::None});
  clip.keys.push_back({7.5, pose, Gait::None});
  pose[PoseField::Yaw] = -90;
  clip.keys.push_back({8.3, pose, Gait::None});
  pose[PoseField::X] = -2.9;
  clip.keys.push_back({11.3, pose, Gait::Walk});
  clip.duration = 12.0;
  return clip;
}

}  // namespace

std::int64_t MotionClip::frameCount() const { return static_cast<std::int64_t>(std::lround(duration * fps)) + 1; }

BodyPose MotionClip::poseAt(double seconds) const {
  if (keys.empty()) return standingPose();
  if (seconds <= keys.front().time) return keys.front().pose;
  if (seconds >= keys.back().time) return keys.back().pose;
  const auto next = std::upper_bound(keys.begin(), keys.end(), seconds,
                                     [](double t, const MotionKey& k) { return t < k.time; });
  const MotionKey& b = *next;
  const MotionKey& a = *(next - 1);
  const double u = (seconds - a.time) / (b.time - a.time);
  const double eased = smoothstep(u);
  BodyPose pose;
  for (int i = 0; i < kPoseFieldCount; ++i) pose.values[i] = a.pose.values[i] + eased * (b.pose.values[i] - a.pose.values[i]);
  if (b.gait == Gait::Walk) {
    // Constant walking speed; the cycle follows the distance covered.
    const double dx = b.pose[PoseField::X] - a.pose[PoseField::X];
    const double dz = b.pose[PoseField::Z] - a.pose[PoseField::Z];
    pose[PoseField::X] = a.pose[PoseField::X] + u * dx;
    pose[PoseField::Z] = a.pose[PoseField::Z] + u * dz;
    const double length = std::hypot(dx, dz);
    addWalkCycle(u * length, length, pose);
  }
  return pose;
}

MotionClip parseMotionClip(std::string_view json_text, const std::string& origin) {
  json root;
  try {
    root = json::parse(json_text.begin(), json_text.end());
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1E999
    throw Error("motion clip " + origin + ": not valid JSON: " + e.what());
  }
  return parseClipJson(root, origin, std::filesystem::path(origin).stem().string());
}

MotionClip loadMotionClip(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw Error("motion clip " + file.string() + ": no such file");
  MotionClip clip = parseMotionClip(readTextFile(file, "motion clip"), file.string());
  return clip;
}

const std::vector<MotionClip>& builtinClips() {
  static const std::vector<MotionClip> clips = loadBuiltinClips();
  return clips;
}

std::vector<ClipInfo> syntheticClips() {
  std::vector<ClipInfo> out;
  for (const auto& c : builtinClips()) out.push_back({c.name, c.description, c.frameCount(), c.fps});
  return out;
}

const MotionClip& builtinClip(const std::string& name) {
  for (const auto& c : builtinClips())
    if (c.name == name) return c;
  std::string list;
  for (const auto& c : builtinClips()) list += (list.empty() ? "" : ", ") + c.name;
  throw Error("no synthetic clip named '" + name + "' (built-in clips: " + list + "; or give a path to a .json clip)");
}

BodyPose secondPersonPoseAt(double seconds) {
  static const MotionClip clip = makeSecondPersonClip();
  return clip.poseAt(std::fmod(std::max(0.0, seconds), clip.duration));
}

}  // namespace opensf
