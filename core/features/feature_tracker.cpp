#include "core/features/feature_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/features/kalman_predict.h"

namespace opensf {
namespace {
constexpr double kForbidden = 1e9;  // cost of a pair outside the search radius
}

void FeatureTracker::setParams(const Params& params) {
  params_ = params;
  // Constant velocity, dt = one frame: state [x y z vx vy vz], measured [x y z].
  kf_.init(6, 3, 0, CV_32F);
  cv::setIdentity(kf_.transitionMatrix);
  for (int i = 0; i < 3; ++i) kf_.transitionMatrix.at<float>(i, i + 3) = 1.0f;
  kf_.measurementMatrix.setTo(0);
  for (int i = 0; i < 3; ++i) kf_.measurementMatrix.at<float>(i, i) = 1.0f;
  cv::setIdentity(kf_.processNoiseCov, cv::Scalar::all(params.kf_process_noise));
  cv::setIdentity(kf_.measurementNoiseCov, cv::Scalar::all(params.kf_measurement_noise));
  measurement_.create(3, 1, CV_32F);
  std::memcpy(transition_.data(), kf_.transitionMatrix.ptr<float>(0), sizeof transition_);
  std::memcpy(process_noise_.data(), kf_.processNoiseCov.ptr<float>(0), sizeof process_noise_);
}

void FeatureTracker::load(const Track& t) {
  // One filter serves every track. correct() starts from statePre and
  // errorCovPre, so they are loaded too: otherwise a track would be
  // corrected from the prediction of whichever track was predicted last.
  std::memcpy(kf_.statePost.ptr<float>(0), t.kf_state.data(), sizeof(t.kf_state));
  std::memcpy(kf_.errorCovPost.ptr<float>(0), t.kf_cov.data(), sizeof(t.kf_cov));
  kf_.statePost.copyTo(kf_.statePre);
  kf_.errorCovPost.copyTo(kf_.errorCovPre);
}

void FeatureTracker::store(Track& t) const {
  std::memcpy(t.kf_state.data(), kf_.statePost.ptr<float>(0), sizeof(t.kf_state));
  std::memcpy(t.kf_cov.data(), kf_.errorCovPost.ptr<float>(0), sizeof(t.kf_cov));
}

void FeatureTracker::updateTemporal(Track& t, const CameraIntrinsics& camera) const {
  t.relative = {t.kf_state[0], t.kf_state[1], t.kf_state[2]};
  t.velocity = {t.kf_state[3], t.kf_state[4], t.kf_state[5]};
  t.speed = t.velocity.norm();
  t.position = t.relative + state_.torso;
  t.pixel = t.position.z() > 1e-6f ? cv::Point2f(camera.project(t.position).x(), camera.project(t.position).y())
                                   : cv::Point2f(0, 0);
  const int span = std::clamp(params_.temp_timespan, 1, Track::kMaxTimespan);
  t.speed_history[static_cast<std::size_t>(t.history_head)] = t.speed;
  t.history_head = (t.history_head + 1) % Track::kMaxTimespan;
  t.history_count = std::min(t.history_count + 1, Track::kMaxTimespan);
  const int n = std::min(t.history_count, span);
  float sum = 0;
  for (int k = 1; k <= n; ++k)
    sum += t.speed_history[static_cast<std::size_t>((t.history_head - k + Track::kMaxTimespan) % Track::kMaxTimespan)];
  t.summed_speed = sum;
  t.mean_speed = n > 0 ? sum / static_cast<float>(n) : 0.0f;
  ++t.age;
}

void FeatureTracker::process(const FeatureSet& features, const CameraIntrinsics& camera, std::vector<Track>& out) {
  if (features.has_torso) {
    state_.torso = features.torso;
    state_.has_torso = true;
  }
  auto& tracks = state_.tracks;
  // Predict every track one frame ahead (OpenCV copies the prediction into
  // statePost, which is what a track without a measurement keeps); the same
  // floats as kf_.predict() after load(t), without its gemm calls.
  for (Track& t : tracks) kalmanPredict6(transition_, process_noise_, t.kf_state, t.kf_cov);

  // Rows: tracks; columns: features, then one "unmatched" column per track at
  // the cost of the search radius. Minimising the total then maximises the
  // sum of (radius - distance) over the matched pairs: a global, gated match.
  const int n_tracks = static_cast<int>(tracks.size());
  const int n_features = state_.has_torso ? static_cast<int>(features.points.size()) : 0;
  const int cols = n_features + n_tracks;
  const double radius = params_.search_radius;
  cost_.assign(static_cast<std::size_t>(n_tracks) * static_cast<std::size_t>(cols), kForbidden);
  for (int r = 0; r < n_tracks; ++r) {
    const Track& t = tracks[static_cast<std::size_t>(r)];
    const Eigen::Vector3f predicted{t.kf_state[0], t.kf_state[1], t.kf_state[2]};
    double* row = cost_.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(cols);
    for (int f = 0; f < n_features; ++f) {
      const Eigen::Vector3f rel = features.points[static_cast<std::size_t>(f)].position - state_.torso;
      const double d = (rel - predicted).norm();
      if (d <= radius) row[f] = d;
    }
    row[n_features + r] = radius;
  }
  hungarian_.solve(cost_, n_tracks, cols, assignment_);

  feature_used_.assign(static_cast<std::size_t>(n_features), 0);
  for (int r = 0; r < n_tracks; ++r) {
    Track& t = tracks[static_cast<std::size_t>(r)];
    const int f = assignment_[static_cast<std::size_t>(r)];
    if (f >= 0 && f < n_features && cost_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(f)] < kForbidden) {
      const FeaturePoint& p = features.points[static_cast<std::size_t>(f)];
      feature_used_[static_cast<std::size_t>(f)] = 1;
      const Eigen::Vector3f rel = p.position - state_.torso;
      for (int i = 0; i < 3; ++i) measurement_.at<float>(i) = rel[i];
      load(t);
      kf_.correct(measurement_);
      store(t);
      t.state = TrackState::Measured;
      t.feature = f;
      t.measured = p.position;
      t.geodesic = p.geodesic;
      ++t.measured_frames;
      t.lost_frames = 0;
    } else {
      // A lost track moves on by its velocity once, then holds there (as the
      // 2012 code holds lost tracks): a velocity carried over ten frames
      // throws the track metres off the body.
      t.state = TrackState::Extrapolated;
      t.feature = -1;
      ++t.lost_frames;
      for (int i = 3; i < 6; ++i) t.kf_state[static_cast<std::size_t>(i)] = 0.0f;
    }
  }
  // Tracks lost for longer than their lifespan end here.
  std::erase_if(tracks, [&](const Track& t) { return t.lost_frames > params_.lifespan; });

  for (int f = 0; f < n_features; ++f) {
    if (feature_used_[static_cast<std::size_t>(f)]) continue;
    const FeaturePoint& p = features.points[static_cast<std::size_t>(f)];
    Track t;
    t.id = state_.next_id++;
    t.feature = f;
    t.measured = p.position;
    t.geodesic = p.geodesic;
    t.measured_frames = 1;
    const Eigen::Vector3f rel = p.position - state_.torso;
    // The first estimate is the measurement itself, P0 = I.
    t.kf_state = {rel.x(), rel.y(), rel.z(), 0, 0, 0};
    for (int i = 0; i < 6; ++i) t.kf_cov[static_cast<std::size_t>(i * 7)] = 1.0f;
    tracks.push_back(t);
  }
  for (Track& t : tracks) updateTemporal(t, camera);
  // By id: new tracks come last with the next ids and erase_if keeps the
  // order, so the tracks are sorted already (the check is for a state whose
  // ids were set otherwise); a sort of sorted 1.4 KB Tracks still moves some.
  const auto by_id = [](const Track& a, const Track& b) { return a.id < b.id; };
  if (!std::is_sorted(tracks.begin(), tracks.end(), by_id)) std::sort(tracks.begin(), tracks.end(), by_id);
  out = tracks;
}

}  // namespace opensf
