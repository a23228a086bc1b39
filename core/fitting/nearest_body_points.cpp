#include "core/fitting/nearest_body_points.h"

#include <algorithm>
#include <cmath>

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

void PointIndex::build(std::vector<float>&& xyz, int max_leaf_size) {
  xyz_ = std::move(xyz);
  count_ = static_cast<int>(xyz_.size() / 3);
  impl_->tree.reset();
  if (count_ == 0) return;
  impl_->data = flann::Matrix<float>(xyz_.data(), count_, 3);
  impl_->tree = std::make_unique<flann::KDTreeSingleIndex<flann::L2<float>>>(
      impl_->data, flann::KDTreeSingleIndexParams(std::max(1, max_leaf_size)));
  impl_->tree->buildIndex();
}

void PointIndex::clear() {
  impl_->tree.reset();
  xyz_.clear();
  count_ = 0;
}

int PointIndex::nearest(const Eigen::Vector3f& query, int k, std::vector<int>& indices) {
  k = std::min(k, count_);
  indices.assign(k, -1);
  if (k == 0) return 0;
  dists_.assign(k, 0.f);
  float q[3] = {query.x(), query.y(), query.z()};
  flann::Matrix<float> query_matrix(q, 1, 3);
  flann::Matrix<int> index_matrix(indices.data(), 1, k);
  flann::Matrix<float> dist_matrix(dists_.data(), 1, k);
  impl_->tree->knnSearch(query_matrix, index_matrix, dist_matrix, k, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED));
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
  std::vector<float> xyz;
  const int step = cloud_step_;
  if (depth_ && user_mask_ && !depth_->empty() && !user_mask_->empty()) {
    const cv::Mat1w& depth = *depth_;
    const cv::Mat1b& user_mask = *user_mask_;
    xyz.reserve(3 * (user_mask.rows / step + 1) * (user_mask.cols / step + 1) / 4);
    for (int y = 0; y < user_mask.rows; y += step) {
      const auto* m = user_mask.ptr<std::uint8_t>(y);
      const auto* d = depth.ptr<std::uint16_t>(y);
      for (int x = 0; x < user_mask.cols; x += step) {
        if (!m[x] || !d[x]) continue;
        const Eigen::Vector3f p = camera_->backProject(static_cast<float>(x), static_cast<float>(y), d[x] * 0.001f);
        xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
      }
    }
  }
  cloud_.build(std::move(xyz), params_.depth_max_leaf_size);
  return cloud_;
}

void NearestBodyPoints::buildPath(int slot, const FeatureSet& features, int feature, const GeodesicMap& map) {
  if (slot >= static_cast<int>(paths_.size())) paths_.resize(slot + 1);
  std::vector<float> xyz;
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
      xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
    }
  }
  paths_[slot].build(std::move(xyz), params_.geo_max_leaf_size);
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

bool NearestBodyPoints::meanNearestOnPath(int slot, const Eigen::Vector3f& query, Eigen::Vector3f& mean) {
  return hasPath(slot) && meanNearest(paths_[slot], query, mean);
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

bool NearestBodyPoints::foremostNearInCloud(const Eigen::Vector3f& query, Eigen::Vector3f& point) {
  PointIndex& index = cloud();
  const int n = index.nearest(query, kNeighbours, indices_);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p = index.point(indices_[i]);
    if (i == 0 || p.z() < point.z()) point = p;
  }
  return n > 0;
}

}  // namespace opensf
