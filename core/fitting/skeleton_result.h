#pragma once
// What the skeleton fitter produced for one frame, as a value: the joints of
// the chosen model in its own order (bones are joint -> parent), each with a
// state and a confidence as NiTE and the Kinect SDK report them, and the
// label the classifier gave each feature track.
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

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

struct SkeletonResult {
  std::string_view model;      // "upper", "lower", "full", "simple", "manipulator"
  bool fitted = false;         // false until the fitter engaged on a user
  std::vector<SkeletonJoint> joints;  // the model's joints, always all of them
  std::vector<TrackLabel> labels;     // classified tracks this frame
  float size = 1;              // overall scale of the skeleton (1 = reference body)
  float energy = 0;            // the minimiser's final energy
  int iterations = 0;          // minimiser iterations spent this frame

  const SkeletonJoint* find(std::string_view name) const {
    for (const auto& j : joints)
      if (j.name == name) return &j;
    return nullptr;
  }
  std::string_view labelOf(int track_id) const {
    for (const auto& l : labels)
      if (l.track_id == track_id) return l.label;
    return {};
  }
};

}  // namespace opensf
