#pragma once
// The skeleton models: a joint hierarchy with bone offsets (a 1.75 m
// reference body), joint-angle limits that keep the search to human poses,
// an overall size, and per joint the energy that places it and the feature
// role its classifier looks for. The five models of the manual are chosen by
// name. Forward kinematics maps a pose (one flat parameter vector) to joint
// positions in camera space (metres; x right, y down, z away).
#include <array>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace opensf {

// The height of the reference body (metres): the body models at size 1.
inline constexpr double kReferenceHeight = 1.75;

// What an end effector is drawn to: the track its classifier labelled.
enum class FeatureRole { None, Head, LeftHand, RightHand, LeftFoot, RightFoot, Effector };
std::string_view featureRoleName(FeatureRole role);  // the joint name it labels a track with

enum class JointEnergy {
  Feature,       // an end effector: its classified feature (extrapolated when there is none)
  GeodesicPath,  // nearest neighbours on the geodesic path of `path_role`'s feature
  BodyCloud,     // nearest neighbours in the user's point cloud
  None,          // carried by its parent only
};

enum class DofKind { TranslateX, TranslateY, TranslateZ, RotateX, RotateY, RotateZ, Extend };

// One degree of freedom at a joint: an elementary rotation (degrees) about an
// axis of the parent's frame, a root translation (metres), or an extension
// factor of the joint's own offset.
struct Dof {
  DofKind kind = DofKind::RotateX;
  double rest = 0;
  double min = 0, max = 0;
  double step = 1;  // the CCD line search's first step
};

struct JointDef {
  std::string_view name;
  int parent = -1;          // kinematic parent; -1 for the root
  int display_parent = -1;  // the bone drawn (shoulders hang from the neck, move with the torso)
  Eigen::Vector3d offset{0, 0, 0};  // from the parent, in the parent's frame, reference size
  std::vector<Dof> dofs;    // applied in order at this joint; they move its children
  JointEnergy energy = JointEnergy::None;
  FeatureRole role = FeatureRole::None;       // Feature: the role it is drawn to
  FeatureRole path_role = FeatureRole::None;  // GeodesicPath: whose path
  // GeodesicPath: past the path's cut end the joint is drawn only sideways
  // onto it, not back along it (the knees: their foot's path, measured from
  // the toes, ends below them; the elbows do better held toward the end).
  bool free_past_path_end = false;
  // Where the feature of an end effector lies relative to the joint (the
  // geodesic extremum is the top of the head, the finger tips, the toes), in
  // the joint's frame at reference size.
  Eigen::Vector3d tip{0, 0, 0};
  double radius = 0.05;     // depth of the joint below the body's visible surface (reference size)
  // The surface seen at the joint's pixel may be another part in front of
  // it (side-on, the far shoulder is behind the near one; in the full body
  // the far hip behind the near leg): its surface target holds it only from
  // the front (off the silhouette, the nearest cloud points still hold it
  // both ways).
  bool may_be_hidden = false;
  bool hidden = false;      // a pivot of the kinematics, not a joint of the model's output
};

struct SkeletonModel {
  std::string_view name;
  std::vector<JointDef> joints;  // parents before children
  bool optimise_size = true;     // the manipulator has no second effector to size it by
  int dofCount() const;
  std::vector<FeatureRole> roles() const;  // the end-effector roles, in joint order
  int find(std::string_view joint) const;  // -1 when absent
};

// "upper", "lower", "full", "simple", "manipulator"; throws Error otherwise.
const SkeletonModel& skeletonModel(std::string_view name);

// A pose: every dof of the model in order (degrees, metres, factors), then
// the overall size as the last entry (1 = reference body).
using PoseVector = Eigen::VectorXd;

struct PosedJoints {
  std::vector<Eigen::Vector3d> position;  // camera space
  std::vector<Eigen::Matrix3d> frame;     // the frame the joint's children and tip hang in
  std::vector<Eigen::Vector3d> tip;       // position of each joint's tip
};

class SkeletonKinematics {
 public:
  explicit SkeletonKinematics(const SkeletonModel& model);
  const SkeletonModel& model() const { return *model_; }
  int size() const { return dof_count_ + 1; }  // pose vector length
  int sizeIndex() const { return dof_count_; }
  int dofBegin(int joint) const { return dof_begin_[joint]; }
  const Dof& dof(int i) const { return *dofs_[i]; }
  int dofJoint(int i) const { return dof_joint_[i]; }

  // The rest pose (arms hanging, facing the camera) with the root at `root`.
  PoseVector restPose(const Eigen::Vector3d& root, double size = 1.0) const;
  // Clamps every entry into its limits.
  void clamp(PoseVector& pose) const;
  void forward(const PoseVector& pose, PosedJoints& out) const;
  // Joint j's position and frame from its parent's (already in `out`) and
  // its own dofs; what forward() does per joint.
  void place(int j, const PoseVector& pose, const PosedJoints& out, Eigen::Vector3d& position,
             Eigen::Matrix3d& frame) const;
  // The rotation of one rotational dof kind by `degrees` (identity otherwise).
  static Eigen::Matrix3d rotation(DofKind kind, double degrees);
  // Joint j and every joint below it (j first): the joints a dof of j moves.
  const std::vector<int>& subtree(int j) const { return subtree_[j]; }

  static constexpr double kMinSize = 0.75, kMaxSize = 1.25;

 private:
  const SkeletonModel* model_;
  int dof_count_ = 0;
  std::vector<int> dof_begin_;
  std::vector<int> dof_joint_;
  std::vector<const Dof*> dofs_;
  std::vector<std::vector<int>> subtree_;
};

}  // namespace opensf
