#pragma once
// One frame from a source: depth in millimetres (0 = no reading), optional
// colour, its index in the source and its timestamp, and the ground truth
// when the source knows it (synthetic scenes, recordings made from them).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace opensf {

struct JointTruth {
  std::string name;               // snake_case: "head", "left_hand", ...
  Eigen::Vector3f position{0, 0, 0};  // camera coordinates, metres
  Eigen::Vector2f pixel{0, 0};
  bool visible = true;            // not occluded and inside the image
};

struct GroundTruth {
  std::vector<JointTruth> joints;
  // Where the head, hands and feet end ("head_top", "left_hand_tip",
  // "right_hand_tip", "left_toe", "right_toe"): what a geodesic feature point
  // should find. Synthetic scenes only (recordings keep the joints).
  std::vector<JointTruth> extremities;
  cv::Mat1b person_mask;  // optional; 255 = person pixel
};

struct Frame {
  cv::Mat1w depth;          // mm, CV_16UC1
  cv::Mat3b color;          // optional, BGR, may be empty
  std::int64_t index = 0;   // 0-based index in the source
  double timestamp = 0.0;   // seconds since the source's first frame
  std::optional<GroundTruth> truth;
};

}  // namespace opensf
