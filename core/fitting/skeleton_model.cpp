#include "core/fitting/skeleton_model.h"

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "core/util/error.h"

namespace opensf {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Reference body: 1.75 m, segment lengths as fractions of height (Drillis &
// Contini, tabulated by Winter). Camera frame, person facing the camera: up
// is -y, the person's right is -x (the image's left), forward is -z.
constexpr double kHeight = kReferenceHeight;
constexpr double kTorsoToNeck = 0.15 * kHeight;
constexpr double kNeckToHead = 0.105 * kHeight;
constexpr double kShoulderHalfWidth = 0.105 * kHeight;
constexpr double kShoulderDrop = 0.015 * kHeight;
constexpr double kUpperArm = 0.186 * kHeight;
constexpr double kForearm = 0.186 * kHeight;  // elbow to palm centre
constexpr double kTorsoToPelvis = 0.13 * kHeight;
constexpr double kHipHalfWidth = 0.055 * kHeight;
constexpr double kHipDrop = 0.03 * kHeight;
constexpr double kThigh = 0.245 * kHeight;
constexpr double kShin = 0.246 * kHeight;

Dof rot(DofKind kind, double rest, double min, double max, double step = 4) {
  return {kind, rest, min, max, step};
}

// The joints of the upper body, rooted at the torso (the root's own dofs
// first). `side` +1 builds the person's right limb (at -x), -1 the left.
std::vector<Dof> rootDofs() {
  return {{DofKind::TranslateX, 0, -8, 8, 0.05},
          {DofKind::TranslateY, 0, -8, 8, 0.05},
          {DofKind::TranslateZ, 0, 0.2, 12, 0.05},
          rot(DofKind::RotateY, 0, -90, 90, 5),   // yaw: turning away from the camera
          rot(DofKind::RotateX, 0, -30, 80, 3),   // pitch: leaning toward the camera (+)
          rot(DofKind::RotateZ, 0, -25, 25, 3)};  // roll: leaning sideways
}

JointDef arm(int torso, double side, std::string_view shoulder) {
  // Abduction (about z) moves the right arm to -x for positive angles, the
  // left arm for negative; flexion (about x) negative brings the arm forward.
  JointDef j{.name = shoulder, .parent = torso, .offset = Vec3(-side * kShoulderHalfWidth, -kTorsoToNeck + kShoulderDrop, 0)};
  j.dofs = {rot(DofKind::RotateZ, side * 8, side > 0 ? -30 : -180, side > 0 ? 180 : 30),
            rot(DofKind::RotateX, 0, -180, 60),
            rot(DofKind::RotateY, 0, -90, 90)};
  j.energy = JointEnergy::BodyCloud;
  j.radius = 0.045;
  j.may_be_hidden = true;
  return j;
}

void addUpperBody(SkeletonModel& m) {
  m.joints.push_back({.name = "torso", .parent = -1, .dofs = rootDofs(), .energy = JointEnergy::BodyCloud, .radius = 0.10});
  const int torso = 0;
  JointDef neck{.name = "neck", .parent = torso, .display_parent = torso, .offset = Vec3(0, -kTorsoToNeck, 0)};
  neck.dofs = {rot(DofKind::RotateX, 0, -45, 45), rot(DofKind::RotateZ, 0, -40, 40)};
  neck.energy = JointEnergy::GeodesicPath;
  neck.path_role = FeatureRole::Head;
  neck.radius = 0.05;
  m.joints.push_back(neck);
  const int neck_index = 1;
  m.joints.push_back({.name = "head", .parent = neck_index, .display_parent = neck_index,
                      .offset = Vec3(0, -kNeckToHead, -0.01 * kHeight), .energy = JointEnergy::Feature,
                      .role = FeatureRole::Head, .tip = Vec3(0, -0.112, 0), .radius = 0.04});
  for (double side : {-1.0, 1.0}) {
    const bool right = side > 0;
    JointDef shoulder = arm(torso, side, right ? "right_shoulder" : "left_shoulder");
    shoulder.display_parent = neck_index;
    m.joints.push_back(shoulder);
    const int s = static_cast<int>(m.joints.size()) - 1;
    JointDef elbow{.name = right ? "right_elbow" : "left_elbow", .parent = s, .display_parent = s,
                   .offset = Vec3(0, kUpperArm, 0)};
    elbow.dofs = {rot(DofKind::RotateX, -10, -160, 0)};
    elbow.energy = JointEnergy::GeodesicPath;
    elbow.path_role = right ? FeatureRole::RightHand : FeatureRole::LeftHand;
    elbow.radius = 0.045;
    m.joints.push_back(elbow);
    const int e = s + 1;
    m.joints.push_back({.name = right ? "right_hand" : "left_hand", .parent = e, .display_parent = e,
                        .offset = Vec3(0, kForearm, 0), .energy = JointEnergy::Feature,
                        .role = right ? FeatureRole::RightHand : FeatureRole::LeftHand,
                        .tip = Vec3(0, 0.085, 0), .radius = 0.015});
  }
}

// Below an upper body (the full body), or alone with a torso of its own.
void addLowerBody(SkeletonModel& m, bool with_upper_body) {
  if (!with_upper_body)
    m.joints.push_back({.name = "torso", .parent = -1, .dofs = rootDofs(), .energy = JointEnergy::BodyCloud, .radius = 0.10});
  const int torso = m.find("torso");
  JointDef pelvis{.name = "pelvis", .parent = torso, .display_parent = torso, .offset = Vec3(0, kTorsoToPelvis, 0)};
  pelvis.dofs = {rot(DofKind::RotateX, 0, -45, 45), rot(DofKind::RotateY, 0, -45, 45)};
  pelvis.energy = JointEnergy::BodyCloud;
  pelvis.radius = 0.11;
  m.joints.push_back(pelvis);
  const int p = static_cast<int>(m.joints.size()) - 1;
  for (double side : {-1.0, 1.0}) {
    const bool right = side > 0;
    JointDef hip{.name = right ? "right_hip" : "left_hip", .parent = p, .display_parent = p,
                 .offset = Vec3(-side * kHipHalfWidth, kHipDrop, 0)};
    hip.dofs = {rot(DofKind::RotateZ, side * 3, side > 0 ? -30 : -70, side > 0 ? 70 : 30),
                rot(DofKind::RotateX, 0, -120, 40)};
    hip.energy = JointEnergy::BodyCloud;
    hip.radius = 0.09;
    // Side-on, the far hip lies behind the near leg, and held to the surface
    // there it turned the full body back toward the camera at a turn's
    // first profile (synthetic:turn, the full body's 24 draws: 10.7 -> 7.3
    // cm held only from the front). Alone, the lower body has nothing else
    // to hold its yaw and depth by: with its hips held only from the front
    // it went 7.7 -> 12.3 cm over the seven draws.
    hip.may_be_hidden = with_upper_body;
    m.joints.push_back(hip);
    const int h = static_cast<int>(m.joints.size()) - 1;
    JointDef knee{.name = right ? "right_knee" : "left_knee", .parent = h, .display_parent = h, .offset = Vec3(0, kThigh, 0)};
    knee.dofs = {rot(DofKind::RotateX, 0, 0, 150)};
    knee.energy = JointEnergy::GeodesicPath;
    knee.path_role = right ? FeatureRole::RightFoot : FeatureRole::LeftFoot;
    knee.free_past_path_end = true;
    knee.radius = 0.06;
    m.joints.push_back(knee);
    m.joints.push_back({.name = right ? "right_foot" : "left_foot", .parent = h + 1, .display_parent = h + 1,
                        .offset = Vec3(0, kShin, 0), .energy = JointEnergy::Feature,
                        .role = right ? FeatureRole::RightFoot : FeatureRole::LeftFoot,
                        .tip = Vec3(0, 0.034, -0.2), .radius = 0.02});
  }
}

SkeletonModel upperModel() {
  SkeletonModel m{.name = "upper"};
  addUpperBody(m);
  return m;
}

SkeletonModel lowerModel() {
  SkeletonModel m{.name = "lower"};
  addLowerBody(m, false);
  return m;
}

SkeletonModel fullModel() {
  SkeletonModel m{.name = "full"};
  addUpperBody(m);
  addLowerBody(m, true);
  return m;
}

// Head and neck as in the upper body; each hand hangs from a hidden shoulder
// pivot by one bone whose length can shorten (the elbow folded).
SkeletonModel simpleModel() {
  SkeletonModel m{.name = "simple"};
  SkeletonModel upper = upperModel();
  for (int i = 0; i < 3; ++i) m.joints.push_back(upper.joints[i]);  // torso, neck, head
  for (double side : {-1.0, 1.0}) {
    const bool right = side > 0;
    JointDef pivot = arm(0, side, right ? "right_arm_pivot" : "left_arm_pivot");
    pivot.dofs.pop_back();  // no twist on a single bone
    pivot.energy = JointEnergy::None;
    pivot.hidden = true;
    m.joints.push_back(pivot);
    const int p = static_cast<int>(m.joints.size()) - 1;
    JointDef hand{.name = right ? "right_hand" : "left_hand", .parent = p, .display_parent = 1,
                  .offset = Vec3(0, kUpperArm + kForearm, 0), .energy = JointEnergy::Feature,
                  .role = right ? FeatureRole::RightHand : FeatureRole::LeftHand,
                  .tip = Vec3(0, 0.085, 0), .radius = 0.015};
    hand.dofs = {{DofKind::Extend, 0.97, 0.25, 1.0, 0.05}};
    m.joints.push_back(hand);
  }
  return m;
}

// A two-bone arm from a free base: the base is held in the body, the end
// effector follows the one classified feature.
SkeletonModel manipulatorModel() {
  SkeletonModel m{.name = "manipulator", .optimise_size = false};
  JointDef base{.name = "base", .parent = -1};
  base.dofs = {{DofKind::TranslateX, 0, -8, 8, 0.05},
               {DofKind::TranslateY, 0, -8, 8, 0.05},
               {DofKind::TranslateZ, 0, 0.2, 12, 0.05},
               rot(DofKind::RotateZ, 0, -180, 180, 5),
               rot(DofKind::RotateX, 0, -180, 180, 5)};
  base.energy = JointEnergy::BodyCloud;
  base.radius = 0.10;
  m.joints.push_back(base);
  JointDef elbow{.name = "elbow", .parent = 0, .display_parent = 0, .offset = Vec3(0, -0.3, 0)};
  elbow.dofs = {rot(DofKind::RotateZ, 0, -150, 150), rot(DofKind::RotateX, 0, -150, 150)};
  elbow.energy = JointEnergy::GeodesicPath;
  elbow.path_role = FeatureRole::Effector;
  elbow.radius = 0.045;
  m.joints.push_back(elbow);
  m.joints.push_back({.name = "end", .parent = 1, .display_parent = 1, .offset = Vec3(0, -0.3, 0),
                      .energy = JointEnergy::Feature, .role = FeatureRole::Effector, .radius = 0.0});
  return m;
}

Mat3 elementary(DofKind kind, double degrees) {
  const double a = degrees * std::numbers::pi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  switch (kind) {
    case DofKind::RotateX: r << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case DofKind::RotateY: r << c, 0, s, 0, 1, 0, -s, 0, c; break;
    case DofKind::RotateZ: r << c, -s, 0, s, c, 0, 0, 0, 1; break;
    default: r.setIdentity(); break;
  }
  return r;
}

}  // namespace

std::string_view featureRoleName(FeatureRole role) {
  switch (role) {
    case FeatureRole::Head: return "head";
    case FeatureRole::LeftHand: return "left_hand";
    case FeatureRole::RightHand: return "right_hand";
    case FeatureRole::LeftFoot: return "left_foot";
    case FeatureRole::RightFoot: return "right_foot";
    case FeatureRole::Effector: return "end";
    case FeatureRole::None: break;
  }
  return "";
}

int SkeletonModel::dofCount() const {
  int n = 0;
  for (const auto& j : joints) n += static_cast<int>(j.dofs.size());
  return n;
}

std::vector<FeatureRole> SkeletonModel::roles() const {
  std::vector<FeatureRole> out;
  for (const auto& j : joints)
    if (j.energy == JointEnergy::Feature) out.push_back(j.role);
  return out;
}

int SkeletonModel::find(std::string_view joint) const {
  for (int i = 0; i < static_cast<int>(joints.size()); ++i)
    if (joints[i].name == joint) return i;
  return -1;
}

const SkeletonModel& skeletonModel(std::string_view name) {
  static const SkeletonModel models[] = {upperModel(), lowerModel(), fullModel(), simpleModel(), manipulatorModel()};
  for (const auto& m : models)
    if (m.name == name) return m;
  throw Error("unknown skeleton model '" + std::string(name) +
              "' (expected upper, lower, full, simple or manipulator)");
}

SkeletonKinematics::SkeletonKinematics(const SkeletonModel& model) : model_(&model) {
  for (int j = 0; j < static_cast<int>(model.joints.size()); ++j) {
    dof_begin_.push_back(dof_count_);
    for (const auto& d : model.joints[j].dofs) {
      dofs_.push_back(&d);
      dof_joint_.push_back(j);
      ++dof_count_;
    }
  }
  // Parents come before children, so a joint's subtree is every later joint
  // whose chain of parents reaches it.
  subtree_.resize(model.joints.size());
  for (int j = 0; j < static_cast<int>(model.joints.size()); ++j)
    for (int k = j; k < static_cast<int>(model.joints.size()); ++k) {
      int a = k;
      while (a > j) a = model.joints[a].parent;
      if (a == j) subtree_[j].push_back(k);
    }
}

PoseVector SkeletonKinematics::restPose(const Eigen::Vector3d& root, double size) const {
  PoseVector pose(this->size());
  for (int i = 0; i < dof_count_; ++i) pose[i] = dofs_[i]->rest;
  for (int i = 0; i < dof_count_; ++i) {
    if (dofs_[i]->kind == DofKind::TranslateX) pose[i] = root.x();
    if (dofs_[i]->kind == DofKind::TranslateY) pose[i] = root.y();
    if (dofs_[i]->kind == DofKind::TranslateZ) pose[i] = root.z();
  }
  pose[dof_count_] = size;
  return pose;
}

void SkeletonKinematics::clamp(PoseVector& pose) const {
  for (int i = 0; i < dof_count_; ++i) pose[i] = std::clamp(pose[i], dofs_[i]->min, dofs_[i]->max);
  pose[dof_count_] = std::clamp(pose[dof_count_], kMinSize, kMaxSize);
}

Mat3 SkeletonKinematics::rotation(DofKind kind, double degrees) { return elementary(kind, degrees); }

void SkeletonKinematics::place(int j, const PoseVector& pose, const PosedJoints& out, Vec3& position,
                               Mat3& frame) const {
  const JointDef& def = model_->joints[j];
  position = Vec3::Zero();
  frame = Mat3::Identity();
  double extend = 1.0;
  int k = dof_begin_[j];
  for (const auto& d : def.dofs) {
    const double v = pose[k++];
    switch (d.kind) {
      case DofKind::TranslateX: position.x() = v; break;
      case DofKind::TranslateY: position.y() = v; break;
      case DofKind::TranslateZ: position.z() = v; break;
      case DofKind::Extend: extend = v; break;
      default: frame = frame * elementary(d.kind, v); break;
    }
  }
  if (def.parent >= 0) {
    const Mat3& parent_frame = out.frame[def.parent];
    position = out.position[def.parent] + parent_frame * (def.offset * (pose[dof_count_] * extend));
    frame = parent_frame * frame;
  }
}

void SkeletonKinematics::forward(const PoseVector& pose, PosedJoints& out) const {
  const auto& joints = model_->joints;
  const std::size_t n = joints.size();
  out.position.resize(n);
  out.frame.resize(n);
  out.tip.resize(n);
  const double size = pose[dof_count_];
  for (std::size_t j = 0; j < n; ++j) {
    place(static_cast<int>(j), pose, out, out.position[j], out.frame[j]);
    out.tip[j] = out.position[j] + out.frame[j] * (joints[j].tip * size);
  }
}

}  // namespace opensf
