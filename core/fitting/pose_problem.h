#pragma once
// The skeleton energy for fixed targets: the weighted squared 3D distances
// of joints (or their tips) to their targets, plus a pull toward the last
// frame's pose that keeps joints without evidence where they were. Both
// minimisers work on it: the manual's CCD (cyclic coordinate descent, each
// dof by a line search on the energy, chains from the end effector up to
// the root) and Levenberg-Marquardt (Eigen's, on the residual vector, with
// the joint limits folded in by a sine mapping).
#include <algorithm>
#include <vector>

#include <Eigen/Core>

#include "core/fitting/skeleton_model.h"

namespace opensf {

struct JointTarget {
  bool active = false;
  bool at_tip = false;   // the target is for the joint's tip (an end effector's feature)
  Eigen::Vector3d point{0, 0, 0};
  double weight = 0;     // of the squared distance
  // The joint may lie anywhere behind the point along its camera ray (a
  // joint that may be hidden: JointDef::may_be_hidden); only in front of
  // it, or beside it, does it cost.
  bool free_behind = false;
  // From the target to where the joint is, less what free_behind allows.
  Eigen::Vector3d offset(const Eigen::Vector3d& joint) const {
    Eigen::Vector3d d = joint - point;
    const double n = point.norm();
    if (free_behind && n > 0) {
      const Eigen::Vector3d ray = point / n;
      d -= ray * std::max(0.0, d.dot(ray));
    }
    return d;
  }
};

class PoseProblem {
 public:
  explicit PoseProblem(const SkeletonKinematics& kinematics) : kin_(&kinematics) {}

  const SkeletonKinematics& kinematics() const { return *kin_; }
  std::vector<JointTarget> targets;   // one per model joint
  PoseVector previous;                // the pull's anchor
  double angle_pull = 0.005;          // per squared radian
  double size_pull = 0.5;             // per squared size unit
  // People's sizes scatter about the reference body's (1.75 m): a weak
  // prior toward it (size_centre 1) holds the size where nothing else does.
  // Per squared size unit (fitting.size_prior). The lower body has no head
  // to hold it up: SkeletonFitter centres it on the size its feet give.
  double size_prior = 0.3;
  double size_centre = 1.0;
  bool optimise_size = true;
  // The root's yaw (its dof `heading_dof`, degrees) drawn toward
  // `heading`; off when the weight is 0 (per squared radian).
  int heading_dof = -1;
  double heading = 0;
  double heading_weight = 0;
  // The half turn the root's yaw may take (dof `heading_dof`): its limits,
  // +-90 degrees, around this centre. 0 faces the camera; +-180 turns the
  // back to it (a person walking away or turning on the spot: SkeletonFitter).
  double heading_centre = 0;

  int residualCount() const;
  void residuals(const PoseVector& pose, Eigen::VectorXd& out) const;
  double energy(const PoseVector& pose) const;
  bool headingActive() const { return heading_dof >= 0 && heading_weight > 0; }
  // The energy's parts: joint j's target term at its position and tip, and
  // the prior on dof i (the pull, the heading; the size's pull at sizeIndex).
  double jointEnergy(int j, const Eigen::Vector3d& position, const Eigen::Vector3d& tip) const {
    const JointTarget& t = targets[j];
    return t.active ? t.weight * t.offset(t.at_tip ? tip : position).squaredNorm() : 0.0;
  }
  double dofPrior(const PoseVector& pose, int i) const;
  // Dof i's limits, the yaw's around heading_centre.
  double dofMin(int i) const { return kin_->dof(i).min + (i == heading_dof ? heading_centre : 0.0); }
  double dofMax(int i) const { return kin_->dof(i).max + (i == heading_dof ? heading_centre : 0.0); }
  // Clamps every entry into its limits (the yaw's window included).
  void clamp(PoseVector& pose) const;

 private:
  const SkeletonKinematics* kin_;
  mutable PosedJoints posed_;
};

struct MinimiserReport {
  double energy = 0;
  int iterations = 0;
};

// One CCD pass: for each end effector, its chain from the effector up to the
// root, each dof by a line search; then the size. `pose` stays in limits.
MinimiserReport minimiseCcd(const PoseProblem& problem, PoseVector& pose, int max_line_steps = 10);
// Levenberg-Marquardt from `pose`, at most `max_evaluations` residual evaluations.
MinimiserReport minimiseLm(const PoseProblem& problem, PoseVector& pose, int max_evaluations);

}  // namespace opensf
