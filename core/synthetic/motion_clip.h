#pragma once
// Motion clips: key poses (joint angles) with timing, read from small JSON
// files (assets/motions/*.json, embedded in the binary at build time, or a
// user's own file). Between keys every field is eased with smoothstep; a
// segment marked "gait": "walk" moves the root at constant speed and adds a
// procedural walk cycle driven by the distance travelled, so feet and arms
// stay in step whatever the speed. The format is described in
// docs/synthetic-scene.md.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/synthetic/body_model.h"

namespace opensf {

enum class Gait { None, Walk };

struct MotionKey {
  double time = 0;  // seconds from the clip's start
  BodyPose pose;    // complete: fields a key leaves out keep the previous key's value
  Gait gait = Gait::None;  // how the segment arriving at this key moves
};

class MotionClip {
 public:
  std::string name;
  std::string description;
  std::string origin;  // "built-in" or the file it came from
  double fps = 30.0;
  double duration = 0;  // seconds; frame count = round(duration * fps) + 1
  double entry_end = 0;  // seconds: the standard entrance (walk in sideways, turn) is over; 0 = none
  std::vector<MotionKey> keys;

  std::int64_t frameCount() const;
  BodyPose poseAt(double seconds) const;
  // When the clip does not hold the person out of view: clamped to the ends.
  BodyPose poseAtFrame(std::int64_t index) const { return poseAt(static_cast<double>(index) / fps); }
};

// Parses clip JSON; `origin` (a file name) is named in every error, with the
// field that is wrong ("keys[3].pose.right_elbow: expected a number").
MotionClip parseMotionClip(std::string_view json_text, const std::string& origin);
MotionClip loadMotionClip(const std::filesystem::path& file);

struct ClipInfo {
  std::string name;
  std::string description;
  std::int64_t frame_count = 0;
  double fps = 30.0;
};

// The clips embedded in the binary, by name (sorted).
const std::vector<MotionClip>& builtinClips();
std::vector<ClipInfo> syntheticClips();
// Throws Error naming the clip and listing the available ones.
const MotionClip& builtinClip(const std::string& name);

// The second person's path: enters at the back of the room, crosses, turns
// and leaves again; `seconds` wraps around, so the pass repeats.
BodyPose secondPersonPoseAt(double seconds);

}  // namespace opensf
