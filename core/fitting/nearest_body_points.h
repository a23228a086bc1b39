#pragma once
// Nearest neighbours on the body, through FLANN KD-trees: the user's point
// cloud (every fitting.nn_depth_step-th pixel of the mask) and the geodesic
// path of each classified feature (every fitting.nn_geo_step-th pixel, the
// part nearest the feature after fitting.nn_geo_cutoff_factor cuts off the
// part toward the centre). Exact search, so results are deterministic.
//
// Most frames ask an index a handful of questions (about five for the cloud,
// a few per path), and a FLANN build costs as much as some forty scans of
// its points (and allocates two vectors per tree node): so the first
// kScanQueries searches of a point set scan it, and the KD-tree is built
// only for an index asked more often. Both give the exact k nearest points
// (the same FLANN result-set rule: nearest first, a tie at the k-th distance
// keeps the point found first), and the point buffers keep their capacity
// from frame to frame.
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/intrinsics.h"
#include "core/features/feature_detector.h"
#include "core/features/geodesic_map.h"

namespace opensf {

class PointIndex {
 public:
  PointIndex();
  ~PointIndex();
  PointIndex(PointIndex&&) noexcept;
  PointIndex& operator=(PointIndex&&) noexcept;

  // A new point set: clear(), add() each point, then finish(). The buffer
  // keeps its capacity; the tree is built on demand, with `max_leaf_size`.
  void clear();
  void add(const Eigen::Vector3f& p) { xyz_.insert(xyz_.end(), {p.x(), p.y(), p.z()}); }
  void finish(int max_leaf_size);
  // Searches answered by a scan before the KD-tree is built.
  static constexpr int kScanQueries = 32;
  bool treeBuilt() const;
  bool empty() const { return count_ == 0; }
  int count() const { return count_; }
  Eigen::Vector3f point(int i) const { return {xyz_[3 * i], xyz_[3 * i + 1], xyz_[3 * i + 2]}; }
  // Up to k nearest points to `query`; returns how many were found.
  int nearest(const Eigen::Vector3f& query, int k, std::vector<int>& indices);

 private:
  int scanNearest(const Eigen::Vector3f& query, int k, std::vector<int>& indices);
  void buildTree();

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<float> xyz_;
  int count_ = 0;
  int max_leaf_size_ = 15;
  int searches_ = 0;  // since clear()
  std::vector<float> dists_;
};

struct NearestBodyParams {
  int depth_step = 3;
  int depth_max_leaf_size = 15;
  int geo_step = 1;
  int geo_max_leaf_size = 15;
  double geo_cutoff_factor = 0.5;
};

class NearestBodyPoints {
 public:
  static constexpr int kNeighbours = 5;

  void setParams(const NearestBodyParams& params) { params_ = params; }
  // This frame's user. The cloud is made on the first query only: most
  // frames never ask (every joint has its feature, path or surface pixel).
  // The images must outlive the frame's queries.
  // `user_pixels` sets the sampling: every fitting.nn_depth_step-th pixel,
  // sparser for a user so near the camera that the cloud would pass
  // kMaxCloudPoints (the build's cost grows with it; 5 nearest points
  // average the same surface).
  void setCloud(const cv::Mat1w& depth, const cv::Mat1b& user_mask, int user_pixels, const CameraIntrinsics& camera);
  static constexpr int kMaxCloudPoints = 2500;
  // The path of feature `feature` into slot `slot` (empty when feature < 0).
  void buildPath(int slot, const FeatureSet& features, int feature, const GeodesicMap& map);

  bool hasPath(int slot) const { return slot < static_cast<int>(paths_.size()) && !paths_[slot].empty(); }
  // Mean of the k nearest cloud / path points; false when there are none.
  bool meanNearestInCloud(const Eigen::Vector3f& query, Eigen::Vector3f& mean);
  // With `free_past_end`, a query past the path's cut end keeps its place
  // along the end's direction (only drawn sideways onto the path).
  bool meanNearestOnPath(int slot, const Eigen::Vector3f& query, bool free_past_end, Eigen::Vector3f& mean);
  // The length of path (metres) whose direction counts as the end's.
  static constexpr float kEndDirectionSpan = 0.05f;
  // The extrapolators' choices among the k nearest cloud points.
  bool topmostNearInCloud(const Eigen::Vector3f& query, Eigen::Vector3f& point);
  // The foremost only when the nearest of them lies within `reach` of the
  // query (false otherwise): a hand is placed on the body under it, not on
  // another limb across an empty space.
  bool foremostNearInCloud(const Eigen::Vector3f& query, float reach, Eigen::Vector3f& point);

 private:
  bool meanNearest(PointIndex& index, const Eigen::Vector3f& query, Eigen::Vector3f& mean);
  PointIndex& cloud();

  NearestBodyParams params_;
  const cv::Mat1w* depth_ = nullptr;
  const cv::Mat1b* user_mask_ = nullptr;
  const CameraIntrinsics* camera_ = nullptr;
  int cloud_step_ = 1;
  bool cloud_built_ = false;
  PointIndex cloud_;
  std::vector<PointIndex> paths_;
  std::vector<int> indices_;
};

}  // namespace opensf
