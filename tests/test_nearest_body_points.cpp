// Nearest neighbours on the body (core/fitting/nearest_body_points): the
// first PointIndex::kScanQueries searches of a point set scan it, later ones
// go through the FLANN KD-tree; both must give the exact k nearest points,
// nearest first.
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/fitting/nearest_body_points.h"
#include "core/fitting/skeleton_fitter.h"

namespace opensf {
namespace {

// A body-like cloud: points on a jittered grid on a bumpy surface (metres).
std::vector<Eigen::Vector3f> bodyCloud(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> jitter(-0.004f, 0.004f);
  std::vector<Eigen::Vector3f> points;
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) {
    const float x = -0.3f + 0.6f * static_cast<float>(i % side) / side + jitter(rng);
    const float y = -0.8f + 1.6f * static_cast<float>(i / side) / side + jitter(rng);
    points.emplace_back(x, y, 2.0f + 0.1f * std::sin(8 * x) * std::cos(5 * y) + jitter(rng));
  }
  return points;
}

// Every point sorted by squared distance (then index): the first k are the answer.
std::vector<int> expectedNearest(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& q, int k) {
  std::vector<float> dist(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float d0 = points[i].x() - q.x(), d1 = points[i].y() - q.y(), d2 = points[i].z() - q.z();
    dist[i] = d0 * d0 + d1 * d1 + d2 * d2;
  }
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return dist[a] < dist[b]; });
  order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(k)));
  return order;
}

TEST(PointIndex, ScanThenTreeGiveTheExactNearestPointsNearestFirst) {
  std::mt19937 rng(7);
  const auto points = bodyCloud(2000, rng);
  PointIndex index;
  index.clear();
  for (const auto& p : points) index.add(p);
  index.finish(15);
  ASSERT_EQ(index.count(), 2000);
  std::uniform_real_distribution<float> coordinate(-0.5f, 0.5f);
  std::vector<int> found;
  for (int q = 0; q < 3 * PointIndex::kScanQueries; ++q) {
    SCOPED_TRACE(q);
    EXPECT_EQ(index.treeBuilt(), q > PointIndex::kScanQueries);
    // Queries near the surface (joints inside the body) and off it.
    const Eigen::Vector3f query(coordinate(rng), 2 * coordinate(rng), 2.0f + coordinate(rng) * (q % 2 ? 0.1f : 1.0f));
    ASSERT_EQ(index.nearest(query, 5, found), 5);
    EXPECT_EQ(found, expectedNearest(points, query, 5));
  }
  EXPECT_TRUE(index.treeBuilt());
}

TEST(PointIndex, AFreshPointSetScansAgainAndFewPointsGiveFewNeighbours) {
  std::mt19937 rng(11);
  PointIndex index;
  index.clear();
  for (const auto& p : bodyCloud(500, rng)) index.add(p);
  index.finish(15);
  std::vector<int> found;
  for (int q = 0; q <= PointIndex::kScanQueries; ++q) index.nearest({0, 0, 2}, 5, found);
  EXPECT_TRUE(index.treeBuilt());

  // The next frame's set: three points, scanned, so no tree.
  const std::vector<Eigen::Vector3f> three = {{0, 0, 2}, {0.1f, 0, 2}, {0.3f, 0, 2}};
  index.clear();
  for (const auto& p : three) index.add(p);
  index.finish(15);
  EXPECT_FALSE(index.treeBuilt());
  ASSERT_EQ(index.nearest({0.25f, 0, 2}, 5, found), 3);
  EXPECT_EQ(found, (std::vector<int>{2, 1, 0}));
  EXPECT_EQ(index.point(2), three[2]);

  index.clear();
  index.finish(15);
  EXPECT_TRUE(index.empty());
  EXPECT_EQ(index.nearest({0, 0, 2}, 5, found), 0);
  EXPECT_TRUE(found.empty());
}

// A lost hand goes to the foremost of the body points near it, but only
// where there are body points near it (SkeletonFitter::kHandReach): after a
// jump its place in the pose can be empty, and the foremost point across
// the gap was the other arm.
TEST(NearestBodyPoints, ForemostOnlyWithinReach) {
  const CameraIntrinsics camera = CameraIntrinsics::kinectV1(64, 48);  // 3.5 cm per pixel at 2 m
  cv::Mat1w depth(48, 64, std::uint16_t{0});
  cv::Mat1b mask(48, 64, std::uint8_t{0});
  depth(cv::Rect(18, 9, 25, 25)).setTo(2000);  // a patch of body 2 m away, sampled every 3 pixels
  mask(cv::Rect(18, 9, 25, 25)).setTo(255);
  depth(21, 30) = 1900;  // one point 10 cm nearer the camera
  NearestBodyPoints nearest;
  nearest.setCloud(depth, mask, cv::countNonZero(mask), camera);
  const auto reach = static_cast<float>(SkeletonFitter::kHandReach);
  // Beside the near point: the nearest is the 2 m point under the query,
  // the foremost of the 5 nearest the near point one sample over.
  const Eigen::Vector3f over_the_body = camera.backProject(33, 21, 1.97f);
  Eigen::Vector3f found;
  ASSERT_TRUE(nearest.foremostNearInCloud(over_the_body, reach, found));
  EXPECT_NEAR(found.z(), 1.9f, 1e-3f);
  // 0.28 m from the nearest body point: no place for the hand.
  const Eigen::Vector3f above_it = camera.backProject(33, 21, 2.0f) + Eigen::Vector3f(0, -0.7f, 0);
  EXPECT_FALSE(nearest.foremostNearInCloud(above_it, reach, found));
  EXPECT_TRUE(nearest.foremostNearInCloud(above_it, 2 * reach, found));
}

}  // namespace
}  // namespace opensf
