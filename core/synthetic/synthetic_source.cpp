#include "core/synthetic/synthetic_source.h"

#include <cmath>

#include "core/util/error.h"

namespace opensf {
namespace {

constexpr std::uint8_t kFirstPersonLabel = 1;
constexpr std::uint8_t kSecondPersonLabel = 2;
constexpr double kSecondPersonHeight = 1.62;

}  // namespace

CameraIntrinsics syntheticCamera(const SyntheticParams& params) {
  if (params.resolution == "320x240") return CameraIntrinsics::kinectV1(320, 240);
  if (params.resolution == "640x480") return CameraIntrinsics::kinectV1(640, 480);
  throw Error("synthetic.resolution: '" + params.resolution + "' is not one of 640x480, 320x240");
}

SyntheticSource::SyntheticSource(MotionClip clip, const SyntheticParams& params, const std::string& name)
    : clip_(std::move(clip)),
      params_(params),
      dimensions_(BodyDimensions::fromHeight(params.height, params.build)),
      second_dimensions_(BodyDimensions::fromHeight(kSecondPersonHeight, 1.0)),
      renderer_(syntheticCamera(params)),
      sensor_(renderer_.camera(), params) {
  info_.kind = "synthetic";
  info_.name = name;
  info_.description = "synthetic scene, clip '" + clip_.name + "'" +
                      (clip_.description.empty() ? std::string() : ": " + clip_.description);
  info_.intrinsics = renderer_.camera();
  info_.fps = clip_.fps;
  info_.frame_count = clip_.frameCount();
  info_.has_color = false;
  info_.has_truth = true;
  info_.notes.push_back("frame 0 is the empty room (background); the person enters after it");
  info_.notes.push_back("ground truth (joints, person mask) is for the first person only");
  if (params.second_person) info_.notes.push_back("a second person walks across the back of the room");
}

PosedBody SyntheticSource::bodyAt(std::int64_t index) const {
  return poseBody(dimensions_, clip_.poseAtFrame(index));
}

void SyntheticSource::render(std::int64_t index, Frame& frame) {
  if (index < 0 || index >= info_.frame_count)
    throw Error("synthetic frame " + std::to_string(index) + " does not exist: " + info_.name + " has frames 0 to " +
                std::to_string(info_.frame_count - 1));
  renderer_.beginFrame();
  const bool people_present = index > 0;
  const PosedBody body = bodyAt(index);
  if (people_present) {
    if (params_.second_person) {
      const double seconds = static_cast<double>(index) / clip_.fps;
      renderer_.drawBody(poseBody(second_dimensions_, secondPersonPoseAt(seconds)), kSecondPersonLabel);
    }
    renderer_.drawBody(body, kFirstPersonLabel);
  }
  // A fresh image every frame: a caller may still hold (share) the last one.
  frame.depth = cv::Mat1w();
  sensor_.apply(renderer_.depth(), frameSeed(static_cast<std::uint64_t>(params_.seed), index), frame.depth);
  frame.color.release();
  frame.index = index;
  frame.timestamp = static_cast<double>(index) / clip_.fps;

  GroundTruth truth;
  cv::compare(renderer_.labels(), kFirstPersonLabel, truth.person_mask, cv::CMP_EQ);
  const CameraIntrinsics& camera = renderer_.camera();
  const cv::Mat1f& depth = renderer_.depth();
  const cv::Mat1b& labels = renderer_.labels();
  // Visible: the surface seen at the point's pixel is this person, and not so
  // far in front of the point that something else covers it.
  const auto visible = [&](const Eigen::Vector3f& position, float tolerance) {
    const Eigen::Vector2f pixel = camera.project(position);
    const int u = static_cast<int>(std::lround(pixel.x()));
    const int v = static_cast<int>(std::lround(pixel.y()));
    const bool inside = position.z() > 0 && u >= 0 && v >= 0 && u < camera.width && v < camera.height;
    return people_present && inside && labels(v, u) == kFirstPersonLabel && depth(v, u) >= position.z() - tolerance;
  };
  truth.joints.reserve(kJointCount);
  for (int i = 0; i < kJointCount; ++i) {
    JointTruth joint;
    joint.name = std::string(jointName(static_cast<Joint>(i)));
    joint.position = renderer_.worldToCamera(body.joints[i]);
    joint.pixel = camera.project(joint.position);
    joint.visible = visible(joint.position, body.joint_depth_tolerance[i]);
    truth.joints.push_back(std::move(joint));
  }
  // An extremity is tested 2 cm inside its tip (the tip is on the
  // silhouette's edge when seen side-on), with its joint's tolerance.
  truth.extremities.reserve(kExtremityCount);
  for (int i = 0; i < kExtremityCount; ++i) {
    const auto e = static_cast<Extremity>(i);
    JointTruth tip;
    tip.name = std::string(extremityName(e));
    tip.position = renderer_.worldToCamera(body.extremities[i]);
    tip.pixel = camera.project(tip.position);
    tip.visible = visible(renderer_.worldToCamera(body.extremity_inside[i]),
                          body.joint_depth_tolerance[static_cast<int>(extremityJoint(e))]);
    truth.extremities.push_back(std::move(tip));
  }
  frame.truth = std::move(truth);
}

bool SyntheticSource::read(Frame& frame) {
  if (position_ >= info_.frame_count) return false;
  render(position_, frame);
  ++position_;
  return true;
}

void SyntheticSource::seek(std::int64_t index) {
  checkFrameIndex(index);
  position_ = index;
}

std::unique_ptr<SyntheticSource> openSyntheticSource(const std::string& name, const SyntheticParams& params) {
  std::string clip = "demo";
  if (name.size() > std::string("synthetic:").size()) clip = name.substr(std::string("synthetic:").size());
  else if (name != "synthetic" && name != "synthetic:")
    throw Error("source '" + name + "': expected synthetic or synthetic:CLIP");
  const bool is_file = clip.find('/') != std::string::npos || clip.ends_with(".json");
  return std::make_unique<SyntheticSource>(is_file ? loadMotionClip(clip) : builtinClip(clip), params, name);
}

}  // namespace opensf
