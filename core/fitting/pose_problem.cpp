#include "core/fitting/pose_problem.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

namespace opensf {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

bool isRotation(DofKind k) { return k == DofKind::RotateX || k == DofKind::RotateY || k == DofKind::RotateZ; }
bool isTranslation(DofKind k) {
  return k == DofKind::TranslateX || k == DofKind::TranslateY || k == DofKind::TranslateZ;
}

}  // namespace

int PoseProblem::residualCount() const {
  int n = 0;
  for (const auto& t : targets) n += t.active ? 3 : 0;
  for (int i = 0; i < kin_->sizeIndex(); ++i) n += isTranslation(kin_->dof(i).kind) ? 0 : 1;
  return n + (optimise_size ? 2 : 0) + (headingActive() ? 1 : 0);
}

void PoseProblem::residuals(const PoseVector& pose, Eigen::VectorXd& out) const {
  kin_->forward(pose, posed_);
  out.resize(residualCount());
  int r = 0;
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const JointTarget& t = targets[j];
    if (!t.active) continue;
    const Eigen::Vector3d& p = t.at_tip ? posed_.tip[j] : posed_.position[j];
    out.segment<3>(r) = std::sqrt(t.weight) * t.offset(p);
    r += 3;
  }
  const double angle = std::sqrt(angle_pull);
  for (int i = 0; i < kin_->sizeIndex(); ++i) {
    const DofKind k = kin_->dof(i).kind;
    if (isTranslation(k)) continue;
    const double unit = isRotation(k) ? kRadiansPerDegree : 1.0;
    out[r++] = angle * (pose[i] - previous[i]) * unit;
  }
  if (optimise_size) {
    out[r++] = std::sqrt(size_pull) * (pose[kin_->sizeIndex()] - previous[kin_->sizeIndex()]);
    out[r++] = std::sqrt(size_prior) * (pose[kin_->sizeIndex()] - size_centre);
  }
  if (headingActive()) out[r++] = std::sqrt(heading_weight) * (pose[heading_dof] - heading) * kRadiansPerDegree;
}

double PoseProblem::dofPrior(const PoseVector& pose, int i) const {
  if (i == kin_->sizeIndex()) {
    if (!optimise_size) return 0;
    const double d = pose[i] - previous[i], r = pose[i] - size_centre;
    return size_pull * d * d + size_prior * r * r;
  }
  const DofKind k = kin_->dof(i).kind;
  if (isTranslation(k)) return 0;
  const double d = (pose[i] - previous[i]) * (isRotation(k) ? kRadiansPerDegree : 1.0);
  double e = angle_pull * d * d;
  if (i == heading_dof && headingActive()) {
    const double h = (pose[i] - heading) * kRadiansPerDegree;
    e += heading_weight * h * h;
  }
  return e;
}

void PoseProblem::clamp(PoseVector& pose) const {
  const double yaw = heading_dof >= 0 ? pose[heading_dof] : 0.0;
  kin_->clamp(pose);
  if (heading_dof >= 0) pose[heading_dof] = std::clamp(yaw, dofMin(heading_dof), dofMax(heading_dof));
}

// The squared norm of residuals(), without building the vector.
double PoseProblem::energy(const PoseVector& pose) const {
  kin_->forward(pose, posed_);
  double e = 0;
  for (std::size_t j = 0; j < targets.size(); ++j)
    e += jointEnergy(static_cast<int>(j), posed_.position[j], posed_.tip[j]);
  for (int i = 0; i <= kin_->sizeIndex(); ++i) e += dofPrior(pose, i);
  return e;
}

namespace {

// Line search on dof i: step, reverse when the energy does not drop, halve
// after both directions failed; stays inside [min, max]. `energy` is the
// current pose's and follows the accepted steps; `evaluate` gives a trial's.
template <class Evaluate>
void lineSearch(PoseVector& pose, int i, double min, double max, double step, int max_steps, double& energy,
                Evaluate&& evaluate) {
  double h = step;
  int failures = 0;
  for (int k = 0; k < max_steps; ++k) {
    const double x = pose[i];
    const double candidate = std::clamp(x + h, min, max);
    if (candidate != x) {
      pose[i] = candidate;
      const double e = evaluate(pose);
      if (e < energy) {
        energy = e;
        failures = 0;
        continue;
      }
      pose[i] = x;
    }
    h = -h;
    if (++failures == 2) {
      h *= 0.5;
      failures = 0;
    }
  }
}

// CCD's energy, kept up to date dof by dof. A dof of joint J moves only J's
// subtree, and moves it rigidly with J's frame: the subtree's positions and
// tips are cached in J's frame, so a trial value costs J's own rotation and
// two matrix-vector products per joint below it, not a forward pass of the
// whole skeleton (which was 80% of the fitting's time).
class CcdEnergy {
 public:
  CcdEnergy(const PoseProblem& problem, const PoseVector& pose)
      : problem_(problem), kin_(problem.kinematics()) {
    kin_.forward(pose, posed_);
    joint_energy_.resize(posed_.position.size());
    total_ = 0;
    for (std::size_t j = 0; j < joint_energy_.size(); ++j) {
      joint_energy_[j] = problem_.jointEnergy(static_cast<int>(j), posed_.position[j], posed_.tip[j]);
      total_ += joint_energy_[j];
    }
    for (int i = 0; i <= kin_.sizeIndex(); ++i) total_ += problem_.dofPrior(pose, i);
  }
  double total() const { return total_; }

  // The line search on one rotation or translation dof, trials through the
  // subtree cache.
  void lineSearch(PoseVector& pose, int i, double min, double max, double step, int max_steps) {
    begin(pose, i);
    const double start = pose[i];
    opensf::lineSearch(pose, i, min, max, step, max_steps, total_,
                       [&](const PoseVector& trial_pose) { return trial(trial_pose, i); });
    if (pose[i] != start) end(pose, i);
  }

 private:
  // Caches the subtree of dof i's joint in that joint's frame.
  void begin(const PoseVector& pose, int i) {
    joint_ = kin_.dofJoint(i);
    const std::vector<int>& sub = kin_.subtree(joint_);
    const Eigen::Matrix3d to_local = posed_.frame[joint_].transpose();
    const Eigen::Vector3d origin = posed_.position[joint_];
    local_position_.resize(sub.size());
    local_tip_.resize(sub.size());
    local_frame_.resize(sub.size());
    // A rotation dof's joint frame is parent * (the dofs before) * R(value) *
    // (the dofs after): one sine and cosine per trial.
    kind_ = kin_.dof(i).kind;
    origin_ = posed_.position[joint_];
    if (kind_ == DofKind::RotateX || kind_ == DofKind::RotateY || kind_ == DofKind::RotateZ) {
      const int parent = kin_.model().joints[joint_].parent;
      before_ = parent >= 0 ? posed_.frame[parent] : Eigen::Matrix3d::Identity();
      after_.setIdentity();
      const int first = kin_.dofBegin(joint_);
      const int count = static_cast<int>(kin_.model().joints[joint_].dofs.size());
      for (int d = first; d < first + count; ++d) {
        const Eigen::Matrix3d r = SkeletonKinematics::rotation(kin_.dof(d).kind, pose[d]);
        if (d < i) before_ = before_ * r;
        if (d > i) after_ = after_ * r;
      }
    }
    fixed_ = total_ - problem_.dofPrior(pose, i);
    for (std::size_t s = 0; s < sub.size(); ++s) {
      const int k = sub[s];
      local_position_[s] = to_local * (posed_.position[k] - origin);
      local_tip_[s] = to_local * (posed_.tip[k] - origin);
      local_frame_[s] = to_local * posed_.frame[k];
      fixed_ -= joint_energy_[k];
    }
  }
  // The energy with pose[i] changed.
  double trial(const PoseVector& pose, int i) {
    place(pose, i);
    const std::vector<int>& sub = kin_.subtree(joint_);
    double e = fixed_ + problem_.dofPrior(pose, i);
    for (std::size_t s = 0; s < sub.size(); ++s)
      e += problem_.jointEnergy(sub[s], trial_origin_ + trial_frame_ * local_position_[s],
                                trial_origin_ + trial_frame_ * local_tip_[s]);
    return e;
  }
  // Joint J's origin and frame with pose[i] as it is now.
  void place(const PoseVector& pose, int i) {
    switch (kind_) {
      case DofKind::RotateX:
      case DofKind::RotateY:
      case DofKind::RotateZ:
        trial_origin_ = origin_;
        trial_frame_ = before_ * SkeletonKinematics::rotation(kind_, pose[i]) * after_;
        break;
      default:  // translations, extension: the joint's own placement
        kin_.place(joint_, pose, posed_, trial_origin_, trial_frame_);
        break;
    }
  }
  // Writes the accepted placement back into the posed joints.
  void end(const PoseVector& pose, int i) {
    place(pose, i);
    const std::vector<int>& sub = kin_.subtree(joint_);
    for (std::size_t s = 0; s < sub.size(); ++s) {
      const int k = sub[s];
      posed_.position[k] = trial_origin_ + trial_frame_ * local_position_[s];
      posed_.tip[k] = trial_origin_ + trial_frame_ * local_tip_[s];
      posed_.frame[k] = trial_frame_ * local_frame_[s];
      joint_energy_[k] = problem_.jointEnergy(k, posed_.position[k], posed_.tip[k]);
    }
  }

  const PoseProblem& problem_;
  const SkeletonKinematics& kin_;
  PosedJoints posed_;
  std::vector<double> joint_energy_;
  double total_ = 0;
  // The line search in progress.
  int joint_ = 0;
  DofKind kind_ = DofKind::RotateX;
  Eigen::Vector3d origin_;
  Eigen::Matrix3d before_, after_;
  double fixed_ = 0;  // the energy of everything the dof does not move
  Eigen::Vector3d trial_origin_;
  Eigen::Matrix3d trial_frame_;
  std::vector<Eigen::Vector3d> local_position_, local_tip_;
  std::vector<Eigen::Matrix3d> local_frame_;
};

}  // namespace

MinimiserReport minimiseCcd(const PoseProblem& problem, PoseVector& pose, int max_line_steps) {
  const SkeletonKinematics& kin = problem.kinematics();
  const auto& joints = kin.model().joints;
  problem.clamp(pose);
  CcdEnergy energy(problem, pose);
  for (int effector = 0; effector < static_cast<int>(joints.size()); ++effector) {
    if (joints[effector].energy != JointEnergy::Feature) continue;
    for (int j = effector; j >= 0; j = joints[j].parent) {
      const int begin = kin.dofBegin(j);
      for (int d = 0; d < static_cast<int>(joints[j].dofs.size()); ++d) {
        const int i = begin + d;
        energy.lineSearch(pose, i, problem.dofMin(i), problem.dofMax(i), joints[j].dofs[d].step, max_line_steps);
      }
    }
  }
  double e = energy.total();
  // The size scales every bone: a trial is a whole forward pass.
  if (problem.optimise_size)
    lineSearch(pose, kin.sizeIndex(), SkeletonKinematics::kMinSize, SkeletonKinematics::kMaxSize, 0.02, max_line_steps,
               e, [&](const PoseVector& p) { return problem.energy(p); });
  return {e, 1};
}

namespace {

// LM works on unbounded u: a bounded dof is centre + half * sin(u).
struct BoundedMap {
  std::vector<double> centre, half;
  std::vector<char> bounded;

  explicit BoundedMap(const PoseProblem& problem) {
    const SkeletonKinematics& kin = problem.kinematics();
    const int n = kin.size();
    centre.resize(n);
    half.resize(n);
    bounded.resize(n);
    for (int i = 0; i < n; ++i) {
      double lo = SkeletonKinematics::kMinSize, hi = SkeletonKinematics::kMaxSize;
      bool b = true;
      if (i < kin.sizeIndex()) {
        lo = problem.dofMin(i);
        hi = problem.dofMax(i);
        b = !isTranslation(kin.dof(i).kind);
      }
      centre[i] = 0.5 * (lo + hi);
      half[i] = 0.5 * (hi - lo);
      bounded[i] = b;
    }
  }
  void toPose(const Eigen::VectorXd& u, PoseVector& pose) const {
    pose.resize(u.size());
    for (int i = 0; i < u.size(); ++i) pose[i] = bounded[i] ? centre[i] + half[i] * std::sin(u[i]) : u[i];
  }
  Eigen::VectorXd fromPose(const PoseVector& pose) const {
    Eigen::VectorXd u(pose.size());
    for (int i = 0; i < pose.size(); ++i)
      u[i] = bounded[i] ? std::asin(std::clamp((pose[i] - centre[i]) / half[i], -1.0, 1.0)) : pose[i];
    return u;
  }
};

struct LmFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const PoseProblem* problem;
  const BoundedMap* map;
  bool fixed_size;
  double size;
  mutable PoseVector pose;
  mutable Eigen::VectorXd residuals;

  int inputs() const { return problem->kinematics().size(); }
  // Eigen's LM refuses fewer residuals than unknowns (a frame with few
  // targets): zeros pad them, changing nothing else.
  int values() const { return std::max(problem->residualCount(), inputs()); }
  int operator()(const Eigen::VectorXd& u, Eigen::VectorXd& r) const {
    map->toPose(u, pose);
    if (fixed_size) pose[problem->kinematics().sizeIndex()] = size;
    problem->residuals(pose, residuals);
    r.setZero(values());
    r.head(residuals.size()) = residuals;
    return 0;
  }
};

}  // namespace

MinimiserReport minimiseLm(const PoseProblem& problem, PoseVector& pose, int max_evaluations) {
  const SkeletonKinematics& kin = problem.kinematics();
  problem.clamp(pose);
  const BoundedMap map(problem);
  LmFunctor f{&problem, &map, !problem.optimise_size, pose[kin.sizeIndex()], {}, {}};
  Eigen::NumericalDiff<LmFunctor> diff(f);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<LmFunctor>> lm(diff);
  lm.parameters.maxfev = max_evaluations;
  lm.parameters.xtol = 1e-6;
  lm.parameters.ftol = 1e-8;
  Eigen::VectorXd u = map.fromPose(pose);
  lm.minimize(u);
  PoseVector result;
  map.toPose(u, result);
  if (!problem.optimise_size) result[kin.sizeIndex()] = pose[kin.sizeIndex()];
  problem.clamp(result);
  const double before = problem.energy(pose), after = problem.energy(result);
  if (after <= before) pose = result;  // LM never makes the fit worse
  return {std::min(before, after), static_cast<int>(lm.iter)};
}

}  // namespace opensf
