#pragma once
// What the skeleton fitter produced for one frame, as a value: the joints of
// the chosen model in its own order (bones are joint -> parent), each with a
// state and a confidence as NiTE and the Kinect SDK report them, the label
// the classifier gave each feature track, and why each track got its label or
// none (the verdicts).
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/fitting/skeleton_model.h"

namespace opensf {

enum class JointState {
  NotTracked,  // no evidence: the joint keeps its last or rest pose
  Inferred,    // placed by an extrapolator or only by the body cloud
  Tracked,     // drawn to a classified feature or well supported by data
};
inline std::string_view jointStateName(JointState state) {
  switch (state) {
    case JointState::Tracked: return "tracked";
    case JointState::Inferred: return "inferred";
    case JointState::NotTracked: break;
  }
  return "not_tracked";
}

struct SkeletonJoint {
  std::string_view name;       // snake_case, static storage: "head", "left_hand", ...
  int parent = -1;             // index in SkeletonResult::joints; -1 for the root
  Eigen::Vector3f position{0, 0, 0};  // camera space, metres
  cv::Point2f pixel{0, 0};     // projection into the input image
  float confidence = 0;        // 0..1
  JointState state = JointState::NotTracked;
  int track_id = -1;           // the feature track it is drawn to, -1 none
};

struct TrackLabel {
  int track_id = 0;
  std::string_view label;      // a joint name ("head", "left_hand", ...)
};

// What decided a track's role this frame, per role the classifier looked
// for, in the order of its checks: the later a reason in this list, the
// further the track got (NotChecked first, Chosen last). Numbers, not text:
// the workbench formats them.
enum class VerdictReason : std::uint8_t {
  NotChecked,        // the model has no such role
  RoleTaken,         // another track holds the role (other)
  NoTorso,           // no torso this frame: nothing is classified
  LabelledOther,     // this track already holds another role
  Extrapolated,      // not measured this frame
  Protrusion,        // on a protrusion's tip (a part in front of the body): a hand only, where no extremum qualifies and facing the camera
  WaitsForHead,      // hands wait for the head
  AtShoulder,        // hand: value: metres from the fitted shoulder nearest, limit: the least (scaled)
  TooYoung,          // value: age, limit: the role's min lifetime (frames)
  TooFast,           // head: value: mean speed, limit: the max (m/frame)
  NotAboveTorso,     // head: value: height above the torso (m), limit: the least it needs
  TooFarXZ,          // head: value: XZ distance to the torso, limit: the max (m)
  TooLow,            // hand/end: value: metres below the torso, limit: the tolerance
  NotBelowTorso,     // foot: value: metres below the torso, limit: the tolerance
  WrongSide,         // value: metres toward the person's right across the body (<0: left)
  NearCentre,        // geometric rule: value: geodesic distance (m), limit: the minimum (scaled)
  TooSlow,           // motion rule: value: summed speed, limit: the minimum
  TooSlowNow,        // end, motion rule: value: speed, limit: the minimum (m/frame)
  Outranked,         // qualified, another track (other) ranked first; value: this one's, limit: the winner's
  Kept,              // labelled on an earlier frame: a label stays until its track is lost
  Chosen,            // qualified and ranked first; value: the ranking quantity, limit: the rule's
};

// How the qualifying tracks are ranked for a role.
enum class VerdictRanking : std::uint8_t {
  None,
  HighestAboveTorso,  // head, motion rule: value = height above the torso; limit = max XZ distance
  NearestInXZ,        // head, geometric rule: value = XZ distance; limit = max XZ distance
  FarthestAlongBody,  // hands, end: value = geodesic distance; limit = the minimum
  Lowest,             // feet: value = metres below the torso; limit = the tolerance
  TookLostLabel,      // hands, Chosen only: moved on from lost track `other`; value = geodesic, limit = the least it needed
};

struct RoleCheck {
  VerdictReason reason = VerdictReason::NotChecked;
  VerdictRanking ranking = VerdictRanking::None;  // for Outranked and Chosen
  float value = 0;
  float limit = 0;
  int other = -1;  // the track that holds the role or ranked first
};

constexpr int kFeatureRoleCount = static_cast<int>(FeatureRole::Effector) + 1;

struct TrackVerdict {
  int track_id = 0;
  FeatureRole role = FeatureRole::None;         // its label after this frame
  std::array<RoleCheck, kFeatureRoleCount> checks{};  // indexed by FeatureRole

  const RoleCheck& check(FeatureRole r) const { return checks[static_cast<std::size_t>(r)]; }
  // The role whose check explains the verdict: its own when labelled, else
  // the role it came closest to (the latest reason; the first such role).
  FeatureRole summaryRole() const {
    if (role != FeatureRole::None) return role;
    FeatureRole best = FeatureRole::None;
    for (int r = 1; r < kFeatureRoleCount; ++r)
      if (checks[static_cast<std::size_t>(r)].reason > check(best).reason) best = static_cast<FeatureRole>(r);
    return best;
  }
};

struct SkeletonResult {
  std::string_view model;      // "upper", "lower", "full", "simple", "manipulator"
  bool fitted = false;         // false until the fitter engaged on a user
  std::vector<SkeletonJoint> joints;  // the model's joints, always all of them
  std::vector<TrackLabel> labels;     // classified tracks this frame
  std::vector<TrackVerdict> verdicts;  // one per track of the frame, in its order
  std::vector<double> pose;    // the fitted pose (SkeletonKinematics' order, size last); empty unfitted
  float size = 1;              // overall scale of the skeleton (1 = reference body)
  float yaw_window_centre = 0; // the root yaw's limits are shifted by it (degrees; 180: back to the camera)
  // Where the torso faces (the root's yaw, degrees, -180 to 180; the pelvis
  // turns +-45 on its own): 0 toward the camera, 90 toward the image's left,
  // -90 its right, +-180 away. 0 for a model without a yaw (the manipulator).
  float yaw = 0;
  float energy = 0;            // the minimiser's final energy
  int iterations = 0;          // minimiser iterations spent this frame

  const SkeletonJoint* find(std::string_view name) const {
    for (const auto& j : joints)
      if (j.name == name) return &j;
    return nullptr;
  }
  const TrackVerdict* verdictOf(int track_id) const {
    for (const auto& v : verdicts)
      if (v.track_id == track_id) return &v;
    return nullptr;
  }
  std::string_view labelOf(int track_id) const {
    for (const auto& l : labels)
      if (l.track_id == track_id) return l.label;
    return {};
  }
};

}  // namespace opensf
