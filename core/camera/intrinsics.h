#pragma once
// Pinhole depth-camera intrinsics (OpenCV convention: x right, y down, z
// forward; metres in the core). The manual's getProjMat is projection().
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace opensf {

struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 575.8;
  double fy = 575.8;
  double cx = 319.5;
  double cy = 239.5;

  // Kinect v1 nominal depth intrinsics at 640x480, scaled to width x height.
  static CameraIntrinsics kinectV1(int width = 640, int height = 480);
  // The same camera seen at another resolution (pixel centres stay put).
  CameraIntrinsics scaled(int new_width, int new_height) const;

  // The 3x4 projection matrix K [I | 0].
  Eigen::Matrix<double, 3, 4> projection() const;
  // Pixel (u, v) of a camera-space point; z must be > 0.
  Eigen::Vector2f project(const Eigen::Vector3f& point) const;
  // Camera-space point of pixel (u, v) at depth z (metres).
  Eigen::Vector3f backProject(float u, float v, float z) const;

  bool operator==(const CameraIntrinsics&) const = default;
};

// Every `step`-th valid pixel of a depth image (mm, 0 = no reading), in metres.
void depthToPointCloud(const cv::Mat1w& depth_mm, const CameraIntrinsics& camera, int step,
                       std::vector<Eigen::Vector3f>& points);

}  // namespace opensf
