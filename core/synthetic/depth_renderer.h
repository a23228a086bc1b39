#pragma once
// Renders the synthetic scene's true depth: the room (floor, back wall, side
// wall, a cabinet) ray-cast once into a cached image, then each body part
// rasterised over its projected bounding box into a z-buffer. Exact
// ray/primitive intersections per covered pixel, no per-pixel search over
// all primitives: a 640x480 frame with one person costs well under a
// millisecond.
#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/intrinsics.h"
#include "core/synthetic/body_model.h"

namespace opensf {

// Where the camera stands in the room and what the room looks like. World
// frame as in body_model.h (y up, origin on the floor below the camera).
struct RoomLayout {
  double camera_height = 1.0;  // m above the floor
  double camera_tilt = 0.0;    // degrees, looking down (level: the person fits from 2.3 m)
  double back_wall_z = 4.0;
  double side_wall_x = 1.6;     // the wall on the camera's right; the left is open (a doorway)
  Eigen::Vector3d cabinet_min{0.55, 0.0, 3.0};
  Eigen::Vector3d cabinet_max{1.35, 0.8, 3.6};
};

class DepthRenderer {
 public:
  static constexpr std::uint8_t kRoomLabel = 0;

  DepthRenderer(const CameraIntrinsics& camera, const RoomLayout& room = {});

  const CameraIntrinsics& camera() const { return camera_; }
  const RoomLayout& room() const { return room_; }
  Eigen::Vector3f worldToCamera(const Eigen::Vector3f& world) const;

  // Starts a frame: depth = the empty room, labels = kRoomLabel.
  void beginFrame();
  // Draws a posed body (world frame) with `label` wherever it is nearest.
  void drawBody(const PosedBody& body, std::uint8_t label);

  // Camera z in metres (every pixel sees at least the back wall).
  const cv::Mat1f& depth() const { return depth_; }
  const cv::Mat1b& labels() const { return labels_; }

 private:
  void renderRoom();
  void drawCapsule(const Capsule& world_capsule, std::uint8_t label);
  void drawEllipsoid(const Ellipsoid& world_ellipsoid, std::uint8_t label);
  // The pixel rectangle covering a camera-space axis-aligned box; empty when
  // the box is off-screen or reaches behind the camera.
  cv::Rect projectedBounds(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) const;

  CameraIntrinsics camera_;
  RoomLayout room_;
  Eigen::Matrix3f world_to_camera_;  // rotation; camera at (0, camera_height, 0)
  Eigen::Vector3f camera_position_;
  std::vector<float> ray_x_;  // per column: (u - cx) / fx, the ray through pixel u at z = 1
  std::vector<float> ray_y_;  // per row
  cv::Mat1f room_depth_;
  cv::Mat1f depth_;
  cv::Mat1b labels_;
};

}  // namespace opensf
