#include "core/fitting/nearest_body_points.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <flann/flann.hpp>

namespace opensf {

struct PointIndex::Impl {
  flann::Matrix<float> data;
  std::unique_ptr<flann::KDTreeSingleIndex<flann::L2<float>>> tree;
};

PointIndex::PointIndex() : impl_(std::make_unique<Impl>()) {}
PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;
PointIndex& PointIndex::operator=(PointIndex&&) noexcept = default;

void PointIndex::clear() {
  impl_->tree.reset();
  xyz_.clear();
  count_ = 0;
  searches_ = 0;
}

void PointIndex::finish(int max_leaf_size) {
  impl_->tree.reset();
  count_ = static_cast<int>(xyz_.size() / 3);
  max_leaf_size_ = std::max(1, max_leaf_size);
  searches_ = 0;
}

bool PointIndex::treeBuilt() const { return impl_->tree != nullptr; }

void PointIndex::buildTree() {
  impl_->data = flann::Matrix<float>(xyz_.data(), count_, 3);
  impl_->tree = std::make_unique<flann::KDTreeSingleIndex<flann::L2<float>>>(
      impl_->data, flann::KDTreeSingleIndexParams(max_leaf_size_));
  impl_->tree->buildIndex();
}

int PointIndex::nearest(const Eigen::Vector3f& query, int k, std::vector<int>& indices) {
  k = std::min(k, count_);
  indices.assign(k, -1);
  if (k == 0) return 0;
  dists_.assign(k, 0.f);
  if (searches_ < kScanQueries && !impl_->tree) {
    ++searches_;
    return scanNearest(query, k, indices);
  }
  if (!impl_->tree) buildTree();
  float q[3] = {query.x(), query.y(), query.z()};
  flann::Matrix<float> query_matrix(q, 1, 3);
  flann::Matrix<int> index_matrix(indices.data(), 1, k);
  flann::Matrix<float> dist_matrix(dists_.data(), 1, k);
  impl_->tree->knnSearch(query_matrix, index_matrix, dist_matrix, k, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED));
  return k;
}

int PointIndex::scanNearest(const Eigen::Vector3f& query, int k, std::vector<int>& indices) {
  // FLANN's exact search in index order: its squared L2 (the same float
  // operations in the same order) and its k-nearest result set (sorted,
  // nearest first; a point no nearer than the k-th is not taken).
  const float qx = query.x(), qy = query.y(), qz = query.z();
  float worst = std::numeric_limits<float>::max();
  int found = 0;
  const float* p = xyz_.data();
  for (int i = 0; i < count_; ++i, p += 3) {
    const float d0 = p[0] - qx, d1 = p[1] - qy, d2 = p[2] - qz;
    const float dist = d0 * d0 + d1 * d1 + d2 * d2;
    if (dist >= worst) continue;
    if (found < k) ++found;
    int at = found - 1;
    for (; at > 0 && dists_[at - 1] > dist; --at) {
      dists_[at] = dists_[at - 1];
      indices[at] = indices[at - 1];
    }
    dists_[at] = dist;
    indices[at] = i;
    if (found == k) worst = dists_[k - 1];
  }
  return k;
}

void NearestBodyPoints::setCloud(const cv::Mat1w& depth, const cv::Mat1b& user_mask, int user_pixels,
                                 const CameraIntrinsics& camera) {
  // Every step-th pixel of rows and columns: about pixels / step^2 points.
  const int sparse = static_cast<int>(std::ceil(std::sqrt(std::max(0, user_pixels) / double(kMaxCloudPoints))));
  cloud_step_ = std::max({1, params_.depth_step, sparse});
  depth_ = &depth;
  user_mask_ = &user_mask;
  camera_ = &camera;
  cloud_built_ = false;
}

PointIndex& NearestBodyPoints::cloud() {
  if (cloud_built_) return cloud_;
  cloud_built_ = true;
  cloud_.clear();
  const int step = cloud_step_;
  if (depth_ && user_mask_ && !depth_->empty() && !user_mask_->empty()) {
    const cv::Mat1w& depth = *depth_;
    const cv::Mat1b& user_mask = *user_mask_;
    for (int y = 0; y < user_mask.rows; y += step) {
      const auto* m = user_mask.ptr<std::uint8_t>(y);
      const auto* d = depth.ptr<std::uint16_t>(y);
      for (int x = 0; x < user_mask.cols; x += step) {
        if (!m[x] || !d[x]) continue;
        cloud_.add(camera_->backProject(static_cast<float>(x), static_cast<float>(y), d[x] * 0.001f));
      }
    }
  }
  cloud_.finish(params_.depth_max_leaf_size);
  return cloud_;
}

void NearestBodyPoints::buildPath(int slot, const FeatureSet& features, int feature, const GeodesicMap& map) {
  if (slot >= static_cast<int>(paths_.size())) paths_.resize(slot + 1);
  PointIndex& path = paths_[slot];
  path.clear();
  if (feature >= 0 && feature < static_cast<int>(features.points.size())) {
    const FeaturePoint& f = features.points[feature];
    // The path runs feature first, centre last: keep the part nearest the feature.
    const double keep = std::clamp(1.0 - params_.geo_cutoff_factor, 0.0, 1.0);
    const int n = static_cast<int>(f.path_length * keep);
    const int step = std::max(1, params_.geo_step);
    for (int i = 0; i < n; i += step) {
      const cv::Point w = features.paths[f.path_begin + i];
      const Eigen::Vector3f p = map.pointAt(w.x, w.y);
      if (p.z() <= 0) continue;
      path.add(p);
    }
  }
  path.finish(params_.geo_max_leaf_size);
}

bool NearestBodyPoints::meanNearest(PointIndex& index, const Eigen::Vector3f& query, Eigen::Vector3f& mean) {
  const int n = index.nearest(query, kNeighbours, indices_);
  if (n == 0) return false;
  mean.setZero();
  for (int i = 0; i < n; ++i) mean += index.point(indices_[i]);
  mean /= static_cast<float>(n);
  return true;
}

bool NearestBodyPoints::meanNearestInCloud(const Eigen::Vector3f& query, Eigen::Vector3f& mean) {
  return meanNearest(cloud(), query, mean);
}

bool NearestBodyPoints::meanNearestOnPath(int slot, const Eigen::Vector3f& query, bool free_past_end, Eigen::Vector3f& mean) {
  if (!hasPath(slot)) return false;
  PointIndex& path = paths_[slot];
  if (!meanNearest(path, query, mean)) return false;
  if (!free_past_end) return true;
  // A query at or past the cut end (its neighbours reach the last point
  // kept) would be drawn back along the path toward that end, which lies
  // wherever the cut factor put it, not where the joint is: a knee past the
  // cut of its foot's path was pulled down, the lower body with it. There
  // the path only tells the joint's sideways place: the part of the pull
  // that points back along the end's direction is dropped.
  const int last = path.count() - 1;
  if (std::find(indices_.begin(), indices_.end(), last) == indices_.end()) return true;
  const Eigen::Vector3f end = path.point(last);
  int back = last;
  while (back > 0 && (path.point(back) - end).squaredNorm() < kEndDirectionSpan * kEndDirectionSpan) --back;
  const Eigen::Vector3f along = end - path.point(back);
  if (along.squaredNorm() == 0) return true;
  const Eigen::Vector3f d = along.normalized();
  const float beyond = (query - mean).dot(d);
  if (beyond > 0) mean += beyond * d;
  return true;
}

bool NearestBodyPoints::topmostNearInCloud(const Eigen::Vector3f& query, Eigen::Vector3f& point) {
  PointIndex& index = cloud();
  const int n = index.nearest(query, kNeighbours, indices_);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = index.point(indices_[i]);
    if (i == 0 || p.y() < point.y()) point = p;
  }
  return n > 0;
}

bool NearestBodyPoints::foremostNearInCloud(const Eigen::Vector3f& query, float reach, Eigen::Vector3f& point) {
  PointIndex& index = cloud();
  const int n = index.nearest(query, kNeighbours, indices_);
  float nearest_distance = std::numeric_limits<float>::infinity();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = index.point(indices_[i]);
    nearest_distance = std::min(nearest_distance, (p - query).norm());
    if (i == 0 || p.z() < point.z()) point = p;
  }
  return n > 0 && nearest_distance <= reach;
}

}  // namespace opensf
