#include "core/camera/intrinsics.h"

namespace opensf {

CameraIntrinsics CameraIntrinsics::kinectV1(int width, int height) {
  return CameraIntrinsics{}.scaled(width, height);
}

CameraIntrinsics CameraIntrinsics::scaled(int new_width, int new_height) const {
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  // Pixel centres: continuous coordinate u + 0.5 scales, so c' = (c + 0.5) s - 0.5.
  return CameraIntrinsics{new_width, new_height, fx * sx, fy * sy, (cx + 0.5) * sx - 0.5,
                          (cy + 0.5) * sy - 0.5};
}

Eigen::Matrix<double, 3, 4> CameraIntrinsics::projection() const {
  Eigen::Matrix<double, 3, 4> p = Eigen::Matrix<double, 3, 4>::Zero();
  p(0, 0) = fx;
  p(1, 1) = fy;
  p(0, 2) = cx;
  p(1, 2) = cy;
  p(2, 2) = 1.0;
  return p;
}

Eigen::Vector2f CameraIntrinsics::project(const Eigen::Vector3f& point) const {
  return {static_cast<float>(fx * point.x() / point.z() + cx),
          static_cast<float>(fy * point.y() / point.z() + cy)};
}

Eigen::Vector3f CameraIntrinsics::backProject(float u, float v, float z) const {
  return {static_cast<float>((u - cx) * z / fx), static_cast<float>((v - cy) * z / fy), z};
}

void depthToPointCloud(const cv::Mat1w& depth_mm, const CameraIntrinsics& camera, int step,
                       std::vector<Eigen::Vector3f>& points) {
  points.clear();
  if (step < 1) step = 1;
  for (int v = 0; v < depth_mm.rows; v += step) {
    const auto* row = depth_mm.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_mm.cols; u += step) {
      if (row[u] == 0) continue;
      points.push_back(camera.backProject(static_cast<float>(u), static_cast<float>(v),
                                          row[u] * 0.001f));
    }
  }
}

}  // namespace opensf
