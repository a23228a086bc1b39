#include "core/segmentation/no_background.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace opensf {
namespace {

// Floor search: inlier band, how much floor there must be, which planes can be one.
constexpr float kFloorInlier = 0.04f;      // RANSAC inlier distance (Kinect depth steps are ~4 cm at 3.5 m)
constexpr float kFloorBelow = 0.15f;       // a point this far below a plane is under it
constexpr float kFloorMinExtentX = 1.0f;   // across the view: a person's arms are not a floor
constexpr float kFloorMinExtentZ = 0.3f;   // along it: a floor seen far off is a strip
constexpr float kFloorMinNormalY = 0.8f;   // |n.y|: the floor faces up within ~37 degrees (camera pitch)
constexpr float kFloorMaxNormalX = 0.35f;  // |n.x|: and the camera is not rolled much
constexpr int kFloorIterations = 200;
constexpr int kFloorSamples = 3000;        // grid cells over the image
constexpr std::size_t kScoreStride = 3;    // a plane is scored on every third sample

// Person shape limits, metres.
constexpr float kPersonMinTop = 0.9f;      // a crouching child, a deep squat
constexpr float kPersonMaxBottom = 0.3f;   // standing or sitting on the floor (its feet)
constexpr float kPersonMaxWidth = 2.2f;    // arms spread
constexpr float kPersonMaxDepth = 1.3f;    // arms reaching forward; a grazing wall is deeper
constexpr float kPiecesMaxDepthGap = 0.5f; // legs and upper body of one person: median depths this close

bool floorFacing(const Eigen::Vector3f& n) {
  return std::abs(n.y()) >= kFloorMinNormalY && std::abs(n.x()) <= kFloorMaxNormalX;
}

// The value at fraction q of `values` (reorders them).
float quantile(std::vector<float>& values, double q) {
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

}  // namespace

void FloorFitter::fit(const cv::Mat1w& depth, const RayTable& rays, int max_mm, FloorPlane& floor) {
  floor = {};
  const int step = std::max(1, static_cast<int>(std::sqrt(double(depth.rows) * depth.cols / kFloorSamples)));
  const int gw = (depth.cols + step - 1) / step, gh = (depth.rows + step - 1) / step;
  grid_.resize(static_cast<std::size_t>(gw * gh));
  has_reading_.assign(static_cast<std::size_t>(gw * gh), 0);
  valid_.clear();
  points_.clear();
  for (int gy = 0; gy < gh; ++gy) {
    const int v = gy * step;
    const auto* d = depth.ptr<std::uint16_t>(v);
    for (int gx = 0; gx < gw; ++gx) {
      const int u = gx * step;
      if (d[u] == 0 || d[u] >= max_mm) continue;
      const float z = d[u] * 0.001f;
      const int cell = gy * gw + gx;
      grid_[static_cast<std::size_t>(cell)] = {rays.rx(u) * z, rays.ry(v) * z, z};
      has_reading_[static_cast<std::size_t>(cell)] = 1;
      valid_.push_back(cell);
      points_.push_back(grid_[static_cast<std::size_t>(cell)]);
    }
  }
  const int n = static_cast<int>(points_.size());
  if (n < 50) return;
  // Three points near each other in the image, any of them anywhere.
  const int reach = std::max(3, gw / 10);
  cv::RNG rng(0x0F5F);  // fixed seed: the same frame always gives the same floor
  const auto neighbour = [&](int cell) -> const Eigen::Vector3f* {
    const int gx = std::clamp(cell % gw + rng.uniform(-reach, reach + 1), 0, gw - 1);
    const int gy = std::clamp(cell / gw + rng.uniform(-reach, reach + 1), 0, gh - 1);
    const int other = gy * gw + gx;
    return other != cell && has_reading_[static_cast<std::size_t>(other)] ? &grid_[static_cast<std::size_t>(other)] : nullptr;
  };
  const int scored = (n + kScoreStride - 1) / kScoreStride;
  const int max_below = std::max(3, scored / 100);
  int best_count = 0;
  Eigen::Vector3f best_normal{0, -1, 0};
  float best_d = 0;
  for (int it = 0; it < kFloorIterations; ++it) {
    const int cell = valid_[static_cast<std::size_t>(rng.uniform(0, n))];
    const Eigen::Vector3f& a = grid_[static_cast<std::size_t>(cell)];
    const Eigen::Vector3f* b = neighbour(cell);
    const Eigen::Vector3f* c = neighbour(cell);
    if (!b || !c) continue;
    const Eigen::Vector3f ab = *b - a, ac = *c - a;
    Eigen::Vector3f normal = ab.cross(ac);
    const float len = normal.norm();
    if (len < 1e-6f || len < 0.25f * ab.norm() * ac.norm()) continue;  // nearly collinear: a poor normal
    normal /= len;
    if (!floorFacing(normal)) continue;
    float d = -normal.dot(a);
    if (d < 0) {  // the camera (origin) on the positive side
      normal = -normal;
      d = -d;
    }
    // The floor is the largest such plane with (almost) nothing under it: a
    // table top or a row of arms has the floor and the legs below.
    // Scored on every kScoreStride-th sample (the refit below uses them all).
    int count = 0, below = 0;
    for (std::size_t i = 0; i < points_.size(); i += kScoreStride) {
      const Eigen::Vector3f& p = points_[i];
      const float h = normal.dot(p) + d;
      count += std::abs(h) < kFloorInlier;
      below += h < -kFloorBelow;
    }
    if (below <= max_below && count > best_count) {
      best_count = count;
      best_normal = normal;
      best_d = d;
    }
  }
  if (best_count < std::max(10, scored / 40)) return;
  // Refine by least squares on the inliers; check it is floor-sized.
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = Eigen::Vector3f::Constant(-1e9f);
  int count = 0;
  for (const auto& p : points_) {
    if (std::abs(best_normal.dot(p) + best_d) >= kFloorInlier) continue;
    mean += p;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    ++count;
  }
  mean /= static_cast<float>(count);
  if (hi.x() - lo.x() < kFloorMinExtentX || hi.z() - lo.z() < kFloorMinExtentZ) return;
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const auto& p : points_) {
    if (std::abs(best_normal.dot(p) + best_d) >= kFloorInlier) continue;
    const Eigen::Vector3f q = p - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver(cov);
  Eigen::Vector3f normal = solver.eigenvectors().col(0);  // smallest eigenvalue
  if (!floorFacing(normal)) normal = best_normal;
  float d = -normal.dot(mean);
  if (d < 0) {
    normal = -normal;
    d = -d;
  }
  floor.found = true;
  floor.normal = normal;
  floor.d = d;
}

PersonShape PersonTest::measure(const cv::Mat1b& labels, std::uint8_t label, cv::Rect box, const cv::Mat1w& depth,
                                const RayTable& rays, const CameraIntrinsics& camera, const FloorPlane& floor) {
  // About 400 pixels on a grid over the box: enough for percentiles.
  PersonShape shape;
  heights_.clear();
  depths_.clear();
  const int step = std::max(1, static_cast<int>(std::sqrt(box.area() / 400.0)));
  for (int v = box.y; v < box.y + box.height; v += step) {
    const auto* l = labels.ptr<std::uint8_t>(v);
    const auto* d = depth.ptr<std::uint16_t>(v);
    for (int u = box.x; u < box.x + box.width; u += step) {
      if (l[u] != label || d[u] == 0) continue;
      const float z = d[u] * 0.001f;
      heights_.push_back(floor.height({rays.rx(u) * z, rays.ry(v) * z, z}));
      depths_.push_back(z);
    }
  }
  if (heights_.empty()) return shape;
  shape.top = quantile(heights_, 0.98);
  shape.bottom = quantile(heights_, 0.02);
  shape.median_depth = quantile(depths_, 0.5);
  shape.width = static_cast<float>(box.width * shape.median_depth / camera.fx);
  shape.depth_extent = quantile(depths_, 0.95) - quantile(depths_, 0.05);
  shape.cut_at_bottom = box.y + box.height >= depth.rows - 2;
  return shape;
}

bool PersonTest::onFloor(const PersonShape& s) { return !s.cut_at_bottom && s.bottom <= kPersonMaxBottom; }

bool PersonTest::isPersonInTwoPieces(const PersonShape& legs, cv::Rect legs_box, const PersonShape& upper,
                                     cv::Rect upper_box, int gap) {
  if (!onFloor(legs) || legs.top >= kPersonMinTop || upper.bottom <= legs.bottom) return false;
  if (std::abs(upper.median_depth - legs.median_depth) > kPiecesMaxDepthGap) return false;
  const int overlap = std::min(legs_box.x + legs_box.width, upper_box.x + upper_box.width) - std::max(legs_box.x, upper_box.x);
  if (overlap <= 0 || upper_box.y + upper_box.height + gap < legs_box.y) return false;
  PersonShape joined = upper;
  joined.bottom = legs.bottom;
  joined.cut_at_bottom = false;
  const cv::Rect box = legs_box | upper_box;
  joined.width = upper.width * static_cast<float>(box.width) / static_cast<float>(std::max(1, upper_box.width));
  joined.depth_extent = std::max(upper.depth_extent, legs.depth_extent);
  return isPerson(joined);
}

bool PersonTest::isPerson(const PersonShape& s) {
  return s.top >= kPersonMinTop && s.top <= PersonTest::kMaxTop && s.width <= kPersonMaxWidth &&
         s.depth_extent <= kPersonMaxDepth && (s.bottom <= kPersonMaxBottom || s.cut_at_bottom);
}

}  // namespace opensf
