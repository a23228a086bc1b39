#pragma once
// The synthetic person: an articulated skeleton posed by joint angles
// (BodyPose), with bone lengths from human proportions scaled by height
// (BodyDimensions), and a surface of capsules and ellipsoids around the bones.
//
// World frame of the scene: metres, x to the camera's right, y up, z away
// from the camera, origin on the floor below the camera. Body frame: x to the
// person's own right, y up, z forward; yaw 0 faces the camera, so the
// person's right side is the camera's left.
#include <array>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace opensf {

enum class Joint {
  Head, Neck, LeftShoulder, RightShoulder, LeftElbow, RightElbow, LeftHand, RightHand,
  Torso, Pelvis, LeftHip, RightHip, LeftKnee, RightKnee, LeftFoot, RightFoot,
};
inline constexpr int kJointCount = 16;
// snake_case, as in JointTruth: "head", "left_shoulder", ...
std::string_view jointName(Joint joint);

// Where the body ends: the surface point at the far end of the head, hand and
// foot pieces (top of the head ellipsoid, tip of the hand ellipsoid along the
// forearm, front of the foot ellipsoid). A geodesic extremum (a feature
// point) lies there, not at the joint centre.
enum class Extremity { HeadTop, LeftHandTip, RightHandTip, LeftToe, RightToe };
inline constexpr int kExtremityCount = 5;
// snake_case: "head_top", "left_hand_tip", "right_hand_tip", "left_toe", "right_toe"
std::string_view extremityName(Extremity extremity);
// The joint whose body piece the extremity ends: Head, LeftHand, ... LeftFoot, RightFoot.
Joint extremityJoint(Extremity extremity);

// The degrees of freedom a motion clip animates. Angles in degrees, positions
// in metres (world floor coordinates). Field names are the clip JSON keys.
enum class PoseField {
  X, Z, Yaw, TorsoPitch, TorsoYaw, HeadPitch, HeadYaw,
  LeftShoulderFlex, LeftShoulderAbduct, LeftShoulderTwist, LeftElbow,
  RightShoulderFlex, RightShoulderAbduct, RightShoulderTwist, RightElbow,
  LeftHipFlex, LeftHipAbduct, LeftKnee, RightHipFlex, RightHipAbduct, RightKnee,
  Count
};
inline constexpr int kPoseFieldCount = static_cast<int>(PoseField::Count);
std::string_view poseFieldName(PoseField field);
// -1 when `name` is not a pose field.
int findPoseField(std::string_view name);

struct BodyPose {
  std::array<double, kPoseFieldCount> values{};
  double& operator[](PoseField f) { return values[static_cast<int>(f)]; }
  double operator[](PoseField f) const { return values[static_cast<int>(f)]; }
};

// A neutral standing pose: arms relaxed at the sides, facing the camera.
BodyPose standingPose();

struct BodyDimensions {
  double height = 1.75;
  double build = 1.0;
  // Bone lengths (joint to joint), metres.
  double upper_arm = 0, lower_arm = 0;  // shoulder-elbow, elbow-hand (palm centre)
  double thigh = 0, shin = 0;           // hip-knee, knee-foot (ankle)
  double neck_to_head = 0, torso_to_neck = 0, pelvis_to_torso = 0;
  double shoulder_half_width = 0, hip_half_width = 0;
  double ankle_height = 0;  // the foot joint is the ankle, this far above the sole
  static BodyDimensions fromHeight(double height, double build = 1.0);
};

// Surface pieces in any frame; a capsule is a segment swept by a sphere.
struct Capsule {
  Eigen::Vector3f a, b;
  float radius;
};
struct Ellipsoid {
  Eigen::Vector3f centre;
  Eigen::Matrix3f axes;  // columns: the semi-axes (direction times radius)
};

struct PosedBody {
  std::array<Eigen::Vector3f, kJointCount> joints;  // world frame
  // How far a joint may lie behind the surface seen in front of it and still
  // count as visible: the radius of the body part around it.
  std::array<float, kJointCount> joint_depth_tolerance;
  // Surface points where the head, hands and feet end (world frame), and a
  // point 2 cm inside the surface behind each, which visibility is tested on
  // (the tip itself lies on the silhouette's edge when seen side-on).
  std::array<Eigen::Vector3f, kExtremityCount> extremities;
  std::array<Eigen::Vector3f, kExtremityCount> extremity_inside;
  std::vector<Capsule> capsules;
  std::vector<Ellipsoid> ellipsoids;
  const Eigen::Vector3f& joint(Joint j) const { return joints[static_cast<int>(j)]; }
  const Eigen::Vector3f& extremity(Extremity e) const { return extremities[static_cast<int>(e)]; }
};

// Forward kinematics; the pelvis height follows from the legs so that the
// lower foot stands on the floor (squats and kicks need no root height key).
PosedBody poseBody(const BodyDimensions& dims, const BodyPose& pose);

}  // namespace opensf
