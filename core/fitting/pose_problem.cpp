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
  return n + (optimise_size ? 1 : 0) + (headingActive() ? 1 : 0);
}

void PoseProblem::residuals(const PoseVector& pose, Eigen::VectorXd& out) const {
  kin_->forward(pose, posed_);
  out.resize(residualCount());
  int r = 0;
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const JointTarget& t = targets[j];
    if (!t.active) continue;
    const Eigen::Vector3d& p = t.at_tip ? posed_.tip[j] : posed_.position[j];
    out.segment<3>(r) = std::sqrt(t.weight) * (p - t.point);
    r += 3;
  }
  const double angle = std::sqrt(angle_pull);
  for (int i = 0; i < kin_->sizeIndex(); ++i) {
    const DofKind k = kin_->dof(i).kind;
    if (isTranslation(k)) continue;
    const double unit = isRotation(k) ? kRadiansPerDegree : 1.0;
    out[r++] = angle * (pose[i] - previous[i]) * unit;
  }
  if (optimise_size) out[r++] = std::sqrt(size_pull) * (pose[kin_->sizeIndex()] - previous[kin_->sizeIndex()]);
  if (headingActive()) out[r++] = std::sqrt(heading_weight) * (pose[heading_dof] - heading) * kRadiansPerDegree;
}

// The squared norm of residuals(), without building the vector: CCD calls
// this hundreds of times per frame.
double PoseProblem::energy(const PoseVector& pose) const {
  kin_->forward(pose, posed_);
  double e = 0;
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const JointTarget& t = targets[j];
    if (t.active) e += t.weight * ((t.at_tip ? posed_.tip[j] : posed_.position[j]) - t.point).squaredNorm();
  }
  double pull = 0;
  for (int i = 0; i < kin_->sizeIndex(); ++i) {
    const DofKind k = kin_->dof(i).kind;
    if (isTranslation(k)) continue;
    const double d = (pose[i] - previous[i]) * (isRotation(k) ? kRadiansPerDegree : 1.0);
    pull += d * d;
  }
  e += angle_pull * pull;
  if (optimise_size) {
    const double d = pose[kin_->sizeIndex()] - previous[kin_->sizeIndex()];
    e += size_pull * d * d;
  }
  if (headingActive()) {
    const double d = (pose[heading_dof] - heading) * kRadiansPerDegree;
    e += heading_weight * d * d;
  }
  return e;
}

namespace {

// Line search on one dof: step, reverse when the energy does not drop, halve
// after both directions failed; stays inside [min, max].
void lineSearch(const PoseProblem& problem, PoseVector& pose, int i, double min, double max, double step,
                int max_steps, double& energy) {
  double h = step;
  int failures = 0;
  for (int k = 0; k < max_steps; ++k) {
    const double x = pose[i];
    const double candidate = std::clamp(x + h, min, max);
    if (candidate != x) {
      pose[i] = candidate;
      const double e = problem.energy(pose);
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

}  // namespace

MinimiserReport minimiseCcd(const PoseProblem& problem, PoseVector& pose, int max_line_steps) {
  const SkeletonKinematics& kin = problem.kinematics();
  const auto& joints = kin.model().joints;
  kin.clamp(pose);
  double energy = problem.energy(pose);
  for (int effector = 0; effector < static_cast<int>(joints.size()); ++effector) {
    if (joints[effector].energy != JointEnergy::Feature) continue;
    for (int j = effector; j >= 0; j = joints[j].parent) {
      const int begin = kin.dofBegin(j);
      for (int d = 0; d < static_cast<int>(joints[j].dofs.size()); ++d) {
        const Dof& dof = joints[j].dofs[d];
        lineSearch(problem, pose, begin + d, dof.min, dof.max, dof.step, max_line_steps, energy);
      }
    }
  }
  if (problem.optimise_size)
    lineSearch(problem, pose, kin.sizeIndex(), SkeletonKinematics::kMinSize, SkeletonKinematics::kMaxSize, 0.02,
               max_line_steps, energy);
  return {energy, 1};
}

namespace {

// LM works on unbounded u: a bounded dof is centre + half * sin(u).
struct BoundedMap {
  std::vector<double> centre, half;
  std::vector<char> bounded;

  explicit BoundedMap(const SkeletonKinematics& kin) {
    const int n = kin.size();
    centre.resize(n);
    half.resize(n);
    bounded.resize(n);
    for (int i = 0; i < n; ++i) {
      double lo = SkeletonKinematics::kMinSize, hi = SkeletonKinematics::kMaxSize;
      bool b = true;
      if (i < kin.sizeIndex()) {
        lo = kin.dof(i).min;
        hi = kin.dof(i).max;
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
  kin.clamp(pose);
  const BoundedMap map(kin);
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
  kin.clamp(result);
  const double before = problem.energy(pose), after = problem.energy(result);
  if (after <= before) pose = result;  // LM never makes the fit worse
  return {std::min(before, after), static_cast<int>(lm.iter)};
}

}  // namespace opensf
