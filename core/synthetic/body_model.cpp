#include "core/synthetic/body_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace opensf {
namespace {

constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "head",      "neck",       "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
    "left_hand", "right_hand", "torso",         "pelvis",         "left_hip",   "right_hip",
    "left_knee", "right_knee", "left_foot",     "right_foot"};

constexpr std::array<std::string_view, kPoseFieldCount> kPoseFieldNames = {
    "x", "z", "yaw", "torso_pitch", "torso_yaw", "head_pitch", "head_yaw",
    "left_shoulder_flex", "left_shoulder_abduct", "left_shoulder_twist", "left_elbow",
    "right_shoulder_flex", "right_shoulder_abduct", "right_shoulder_twist", "right_elbow",
    "left_hip_flex", "left_hip_abduct", "left_knee", "right_hip_flex", "right_hip_abduct", "right_knee"};

constexpr std::array<std::string_view, kExtremityCount> kExtremityNames = {
    "head_top", "left_hand_tip", "right_hand_tip", "left_toe", "right_toe"};

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }
Mat3 rotX(double deg) { return Eigen::AngleAxisd(radians(deg), Vec3::UnitX()).toRotationMatrix(); }
Mat3 rotY(double deg) { return Eigen::AngleAxisd(radians(deg), Vec3::UnitY()).toRotationMatrix(); }
Mat3 rotZ(double deg) { return Eigen::AngleAxisd(radians(deg), Vec3::UnitZ()).toRotationMatrix(); }

// One limb's frames. side = +1 for the right limb, -1 for the left: the left
// limb is the mirror image (x -> -x), which negates abduction and twist.
struct LimbFrames {
  Mat3 upper, lower;
};

LimbFrames armFrames(const Mat3& spine, double side, double flex, double abduct, double twist, double elbow) {
  const Mat3 upper = spine * rotZ(side * abduct) * rotX(-flex) * rotY(side * twist);
  return {upper, upper * rotX(-elbow)};
}

LimbFrames legFrames(const Mat3& body, double side, double flex, double abduct, double knee) {
  const Mat3 upper = body * rotZ(side * abduct) * rotX(-flex);
  return {upper, upper * rotX(knee)};
}

Eigen::Vector3f toFloat(const Vec3& v) { return v.cast<float>(); }

}  // namespace

std::string_view jointName(Joint joint) { return kJointNames[static_cast<int>(joint)]; }
std::string_view extremityName(Extremity extremity) { return kExtremityNames[static_cast<int>(extremity)]; }

Joint extremityJoint(Extremity extremity) {
  switch (extremity) {
    case Extremity::HeadTop: return Joint::Head;
    case Extremity::LeftHandTip: return Joint::LeftHand;
    case Extremity::RightHandTip: return Joint::RightHand;
    case Extremity::LeftToe: return Joint::LeftFoot;
    case Extremity::RightToe: return Joint::RightFoot;
  }
  return Joint::Head;
}

std::string_view poseFieldName(PoseField field) { return kPoseFieldNames[static_cast<int>(field)]; }

int findPoseField(std::string_view name) {
  for (int i = 0; i < kPoseFieldCount; ++i)
    if (kPoseFieldNames[i] == name) return i;
  return -1;
}

BodyPose standingPose() {
  BodyPose p;
  p[PoseField::Z] = 2.9;
  p[PoseField::LeftShoulderAbduct] = 8;
  p[PoseField::RightShoulderAbduct] = 8;
  p[PoseField::LeftElbow] = 10;
  p[PoseField::RightElbow] = 10;
  p[PoseField::LeftHipAbduct] = 3;
  p[PoseField::RightHipAbduct] = 3;
  return p;
}

BodyDimensions BodyDimensions::fromHeight(double height, double build) {
  // Segment lengths as fractions of standing height (Drillis & Contini, as
  // tabulated by Winter, "Biomechanics and Motor Control of Human Movement").
  BodyDimensions d;
  d.height = height;
  d.build = build;
  d.upper_arm = 0.186 * height;
  d.lower_arm = 0.146 * height + 0.04 * height;  // forearm plus wrist to palm centre
  d.thigh = 0.245 * height;
  d.shin = 0.246 * height;
  d.ankle_height = 0.039 * height;
  d.pelvis_to_torso = 0.13 * height;
  d.torso_to_neck = 0.15 * height;
  d.neck_to_head = 0.105 * height;
  d.shoulder_half_width = 0.105 * height;
  d.hip_half_width = 0.055 * height;
  return d;
}

PosedBody poseBody(const BodyDimensions& d, const BodyPose& p) {
  const double s = d.height / 1.75;  // radii were measured on a 1.75 m person
  const double g = d.build;
  const Mat3 identity = Mat3::Identity();
  // Everything first in the body frame with the pelvis at the origin.
  const Mat3 spine = rotY(p[PoseField::TorsoYaw]) * rotX(p[PoseField::TorsoPitch]);
  const Mat3 head_frame = spine * rotY(p[PoseField::HeadYaw]) * rotX(p[PoseField::HeadPitch]);
  const Vec3 up = Vec3::UnitY();

  std::array<Vec3, kJointCount> j;
  auto at = [&j](Joint joint) -> Vec3& { return j[static_cast<int>(joint)]; };
  at(Joint::Pelvis) = Vec3::Zero();
  at(Joint::Torso) = spine * (d.pelvis_to_torso * up);
  at(Joint::Neck) = at(Joint::Torso) + spine * (d.torso_to_neck * up);
  at(Joint::Head) = at(Joint::Neck) + head_frame * Vec3(0, d.neck_to_head, 0.01 * d.height);
  const double shoulder_drop = 0.015 * d.height;
  at(Joint::RightShoulder) = at(Joint::Neck) + spine * Vec3(d.shoulder_half_width, -shoulder_drop, 0);
  at(Joint::LeftShoulder) = at(Joint::Neck) + spine * Vec3(-d.shoulder_half_width, -shoulder_drop, 0);
  const LimbFrames right_arm = armFrames(spine, 1, p[PoseField::RightShoulderFlex], p[PoseField::RightShoulderAbduct],
                                         p[PoseField::RightShoulderTwist], p[PoseField::RightElbow]);
  const LimbFrames left_arm = armFrames(spine, -1, p[PoseField::LeftShoulderFlex], p[PoseField::LeftShoulderAbduct],
                                        p[PoseField::LeftShoulderTwist], p[PoseField::LeftElbow]);
  at(Joint::RightElbow) = at(Joint::RightShoulder) + right_arm.upper * Vec3(0, -d.upper_arm, 0);
  at(Joint::LeftElbow) = at(Joint::LeftShoulder) + left_arm.upper * Vec3(0, -d.upper_arm, 0);
  at(Joint::RightHand) = at(Joint::RightElbow) + right_arm.lower * Vec3(0, -d.lower_arm, 0);
  at(Joint::LeftHand) = at(Joint::LeftElbow) + left_arm.lower * Vec3(0, -d.lower_arm, 0);
  const double hip_drop = 0.03 * d.height;
  at(Joint::RightHip) = Vec3(d.hip_half_width, -hip_drop, 0);
  at(Joint::LeftHip) = Vec3(-d.hip_half_width, -hip_drop, 0);
  const LimbFrames right_leg = legFrames(identity, 1, p[PoseField::RightHipFlex], p[PoseField::RightHipAbduct],
                                         p[PoseField::RightKnee]);
  const LimbFrames left_leg = legFrames(identity, -1, p[PoseField::LeftHipFlex], p[PoseField::LeftHipAbduct],
                                        p[PoseField::LeftKnee]);
  at(Joint::RightKnee) = at(Joint::RightHip) + right_leg.upper * Vec3(0, -d.thigh, 0);
  at(Joint::LeftKnee) = at(Joint::LeftHip) + left_leg.upper * Vec3(0, -d.thigh, 0);
  at(Joint::RightFoot) = at(Joint::RightKnee) + right_leg.lower * Vec3(0, -d.shin, 0);
  at(Joint::LeftFoot) = at(Joint::LeftKnee) + left_leg.lower * Vec3(0, -d.shin, 0);

  // Body frame -> world: yaw about the vertical, pelvis lifted so that the
  // lower ankle is at ankle height above the floor.
  const double lowest_ankle = std::min(at(Joint::RightFoot).y(), at(Joint::LeftFoot).y());
  const Vec3 root(p[PoseField::X], d.ankle_height - lowest_ankle, p[PoseField::Z]);
  // Yaw 0 faces the camera (-z world) with the body's right at world -x.
  const Mat3 body_to_world = rotY(180.0 - p[PoseField::Yaw]);
  auto world = [&](const Vec3& v) { return toFloat(body_to_world * v + root); };
  auto direction = [&](const Vec3& v) { return toFloat(body_to_world * v); };

  PosedBody out;
  for (int i = 0; i < kJointCount; ++i) out.joints[i] = world(j[i]);

  auto capsule = [&](const Vec3& a, const Vec3& b, double r) {
    out.capsules.push_back({world(a), world(b), static_cast<float>(r)});
  };
  auto ellipsoid = [&](const Vec3& centre, const Mat3& frame, double rx, double ry, double rz) {
    Eigen::Matrix3f axes;
    axes.col(0) = direction(frame.col(0) * rx);
    axes.col(1) = direction(frame.col(1) * ry);
    axes.col(2) = direction(frame.col(2) * rz);
    out.ellipsoids.push_back({world(centre), axes});
  };

  // Where a piece ends: its ellipsoid's centre plus one semi-axis; the
  // visibility sample lies 2 cm back toward the centre.
  auto extremity = [&](Extremity e, const Vec3& centre, const Vec3& semi_axis) {
    out.extremities[static_cast<int>(e)] = world(centre + semi_axis);
    out.extremity_inside[static_cast<int>(e)] = world(centre + semi_axis * (1.0 - 0.02 / semi_axis.norm()));
  };

  // Head and neck do not grow with build; the trunk and limbs do.
  ellipsoid(at(Joint::Head), head_frame, 0.076 * s, 0.112 * s, 0.095 * s);
  extremity(Extremity::HeadTop, at(Joint::Head), head_frame * Vec3(0, 0.112 * s, 0));
  capsule(at(Joint::Neck), at(Joint::Head) - head_frame * Vec3(0, 0.07 * s, 0.01 * s), 0.052 * s);
  ellipsoid(at(Joint::Neck) + spine * Vec3(0, -0.16 * s, 0), spine, 0.165 * s * g, 0.15 * s, 0.105 * s * g);
  // The abdomen reaches down into the pelvis so the waist does not pinch.
  ellipsoid(at(Joint::Torso) - spine * Vec3(0, 0.04 * s, 0), spine, 0.145 * s * g, 0.17 * s, 0.1 * s * g);
  ellipsoid(Vec3(0, -0.025 * s, 0), identity, 0.165 * s * g, 0.115 * s, 0.11 * s * g);
  capsule(at(Joint::LeftShoulder), at(Joint::RightShoulder), 0.058 * s * g);
  for (const auto& [shoulder, elbow, hand, arm, tip] :
       {std::tuple{Joint::LeftShoulder, Joint::LeftElbow, Joint::LeftHand, left_arm, Extremity::LeftHandTip},
        std::tuple{Joint::RightShoulder, Joint::RightElbow, Joint::RightHand, right_arm, Extremity::RightHandTip}}) {
    capsule(at(shoulder), at(elbow), 0.047 * s * g);
    const Vec3 wrist = at(elbow) + arm.lower * Vec3(0, -0.146 * d.height, 0);
    capsule(at(elbow), wrist, 0.037 * s * g);
    ellipsoid(at(hand), arm.lower, 0.045 * s, 0.085 * s, 0.024 * s);
    extremity(tip, at(hand), arm.lower * Vec3(0, -0.085 * s, 0));  // the fingertips, along the forearm
  }
  for (const auto& [hip, knee, foot, leg, toe] :
       {std::tuple{Joint::LeftHip, Joint::LeftKnee, Joint::LeftFoot, left_leg, Extremity::LeftToe},
        std::tuple{Joint::RightHip, Joint::RightKnee, Joint::RightFoot, right_leg, Extremity::RightToe}}) {
    capsule(at(hip), at(knee), 0.072 * s * g);
    capsule(at(knee), at(foot), 0.05 * s * g);
    const Vec3 foot_centre = at(foot) + leg.lower * Vec3(0, -0.5 * d.ankle_height, 0.045 * d.height);
    ellipsoid(foot_centre, leg.lower, 0.045 * s, 0.035 * s, 0.12 * s);
    extremity(toe, foot_centre, leg.lower * Vec3(0, 0, 0.12 * s));  // the front of the foot
  }

  // Tolerances: the part's radius plus a margin for the surface's curvature.
  const float margin = 0.04f;
  auto tol = [&](Joint joint, double r) { out.joint_depth_tolerance[static_cast<int>(joint)] = static_cast<float>(r) + margin; };
  tol(Joint::Head, 0.095 * s);
  tol(Joint::Neck, 0.1 * s * g);
  tol(Joint::Torso, 0.1 * s * g);
  tol(Joint::Pelvis, 0.11 * s * g);
  for (Joint joint : {Joint::LeftShoulder, Joint::RightShoulder}) tol(joint, 0.058 * s * g);
  for (Joint joint : {Joint::LeftElbow, Joint::RightElbow}) tol(joint, 0.047 * s * g);
  for (Joint joint : {Joint::LeftHand, Joint::RightHand}) tol(joint, 0.085 * s);  // the hand's long axis
  for (Joint joint : {Joint::LeftHip, Joint::RightHip}) tol(joint, 0.11 * s * g);
  for (Joint joint : {Joint::LeftKnee, Joint::RightKnee}) tol(joint, 0.072 * s * g);
  for (Joint joint : {Joint::LeftFoot, Joint::RightFoot}) tol(joint, 0.05 * s * g);
  return out;
}

}  // namespace opensf
