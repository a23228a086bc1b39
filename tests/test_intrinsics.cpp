#include <gtest/gtest.h>

#include "core/camera/intrinsics.h"

namespace opensf {
namespace {

TEST(Intrinsics, KinectV1Nominal) {
  const auto c = CameraIntrinsics::kinectV1();
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_DOUBLE_EQ(c.fx, 575.8);
  EXPECT_DOUBLE_EQ(c.cx, 319.5);
  const auto half = CameraIntrinsics::kinectV1(320, 240);
  EXPECT_DOUBLE_EQ(half.fx, 287.9);
  EXPECT_DOUBLE_EQ(half.cx, 159.5);
  EXPECT_DOUBLE_EQ(half.cy, 119.5);
}

TEST(Intrinsics, ProjectInvertsBackProject) {
  const auto c = CameraIntrinsics::kinectV1();
  for (float u : {0.f, 100.5f, 319.5f, 639.f})
    for (float v : {0.f, 239.5f, 479.f})
      for (float z : {0.5f, 2.f, 4.5f}) {
        const auto p = c.backProject(u, v, z);
        EXPECT_FLOAT_EQ(p.z(), z);
        const auto px = c.project(p);
        EXPECT_NEAR(px.x(), u, 1e-3);
        EXPECT_NEAR(px.y(), v, 1e-3);
      }
  // The principal point lies on the optical axis.
  const auto axis = c.backProject(319.5f, 239.5f, 2.f);
  EXPECT_FLOAT_EQ(axis.x(), 0.f);
  EXPECT_FLOAT_EQ(axis.y(), 0.f);
}

TEST(Intrinsics, ProjectionMatrixMatchesProject) {
  const auto c = CameraIntrinsics::kinectV1();
  const Eigen::Vector3f p(0.3f, -0.2f, 2.5f);
  const Eigen::Vector3d h = c.projection() * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  const auto px = c.project(p);
  EXPECT_NEAR(h.x() / h.z(), px.x(), 1e-4);
  EXPECT_NEAR(h.y() / h.z(), px.y(), 1e-4);
}

TEST(Intrinsics, PointCloudSkipsMissingReadingsAndSteps) {
  cv::Mat1w depth(4, 6, std::uint16_t{1000});
  depth(1, 2) = 0;
  std::vector<Eigen::Vector3f> points;
  depthToPointCloud(depth, CameraIntrinsics::kinectV1(6, 4), 1, points);
  EXPECT_EQ(points.size(), 23u);
  for (const auto& p : points) EXPECT_FLOAT_EQ(p.z(), 1.0f);
  depthToPointCloud(depth, CameraIntrinsics::kinectV1(6, 4), 2, points);
  EXPECT_EQ(points.size(), 6u);  // rows 0,2 x cols 0,2,4
}

}  // namespace
}  // namespace opensf
