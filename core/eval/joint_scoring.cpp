#include "core/eval/joint_scoring.h"

#include <algorithm>
#include <numeric>

#include "core/util/median.h"

namespace opensf {
namespace {

const JointTruth* findTruth(const GroundTruth& truth, std::string_view name) {
  for (const auto& j : truth.joints)
    if (j.name == name) return &j;
  return nullptr;
}

// "left_hand" <-> "right_hand"; empty for a joint without a side.
std::string otherSide(std::string_view name) {
  if (name.starts_with("left_")) return "right_" + std::string(name.substr(5));
  if (name.starts_with("right_")) return "left_" + std::string(name.substr(6));
  return {};
}

bool isEndEffector(std::string_view name) {
  return name == "head" || name.ends_with("_hand") || name.ends_with("_foot") || name == "end";
}

}  // namespace

double JointScore::meanError() const {
  return errors.empty() ? 0 : std::accumulate(errors.begin(), errors.end(), 0.0) / errors.size();
}

double JointScore::medianError() const { return median(errors); }

JointScore& JointScorer::score(std::string_view name) {
  for (auto& s : scores_)
    if (s.name == name) return s;
  scores_.push_back({.name = std::string(name)});
  return scores_.back();
}

void JointScorer::add(std::int64_t frame_index, const SkeletonResult& skeleton, const GroundTruth& truth) {
  ++frames_;
  bool person = false, full = skeleton.fitted, any_effector = false;
  for (const SkeletonJoint& joint : skeleton.joints) {
    const JointTruth* gt = findTruth(truth, joint.name);
    if (!gt) continue;
    JointScore& s = score(joint.name);
    if (!gt->visible) continue;
    person = true;
    ++s.visible;
    const bool detected = skeleton.fitted && joint.state != JointState::NotTracked;
    if (isEndEffector(joint.name)) {
      any_effector = true;
      full = full && joint.state == JointState::Tracked;
    }
    if (!detected) continue;
    ++s.detected;
    const float error = (joint.position - gt->position).norm();
    s.errors.push_back(error);
    s.within_5cm += error <= 0.05f;
    s.within_10cm += error <= 0.10f;
    const std::string other = otherSide(joint.name);
    if (const JointTruth* mirror = other.empty() ? nullptr : findTruth(truth, other); mirror && mirror->visible) {
      const float to_mirror = (joint.position - mirror->position).norm();
      s.swaps += to_mirror < error && error > 0.10f;
    }
  }
  frames_with_person_ += person;
  if (first_full_ < 0 && person && any_effector && full) first_full_ = frame_index;
}

EvalSummary JointScorer::summary() const {
  EvalSummary out;
  out.joints = scores_;
  out.frames = frames_;
  out.frames_with_person = frames_with_person_;
  out.first_full_skeleton = static_cast<int>(first_full_);
  out.overall.name = "all";
  for (const auto& s : scores_) {
    out.overall.visible += s.visible;
    out.overall.detected += s.detected;
    out.overall.within_5cm += s.within_5cm;
    out.overall.within_10cm += s.within_10cm;
    out.overall.swaps += s.swaps;
    out.overall.errors.insert(out.overall.errors.end(), s.errors.begin(), s.errors.end());
  }
  return out;
}

}  // namespace opensf
