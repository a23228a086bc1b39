#pragma once
// Feature tracking: this frame's features continue last frame's tracks by a
// global (Hungarian) assignment in torso-relative coordinates, gated by
// tracking.search_radius; a track without a feature is extrapolated for
// tracking.lifespan frames and may be picked up again; a feature without a
// track starts a new id. Positions are smoothed by a constant-velocity Kalman
// filter (cv::KalmanFilter). All temporal state is one copyable value.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/camera/intrinsics.h"
#include "core/features/feature_detector.h"
#include "core/features/feature_params.h"
#include "core/features/hungarian.h"

namespace opensf {

enum class TrackState { Measured, Extrapolated };

struct Track {
  static constexpr int kMaxTimespan = 300;  // tracking.temp_timespan's maximum

  int id = 0;
  TrackState state = TrackState::Measured;
  int feature = -1;           // index in this frame's FeatureSet, -1 when extrapolated
  int age = 0;                // frames since the track started
  int measured_frames = 0;    // frames with a feature
  int lost_frames = 0;        // consecutive frames without one
  float geodesic = 0;         // of the last feature, metres
  Eigen::Vector3f position{0, 0, 0};  // filtered, camera space, metres
  Eigen::Vector3f relative{0, 0, 0};  // filtered, relative to the torso
  Eigen::Vector3f measured{0, 0, 0};  // the last feature's position, camera space
  Eigen::Vector3f velocity{0, 0, 0};  // filtered, torso-relative, metres per frame
  float speed = 0;            // |velocity|
  float summed_speed = 0;     // over the last temp_timespan frames
  float mean_speed = 0;       // summed_speed / frames in the window
  cv::Point2f pixel{0, 0};    // projection of `position`

  // Kalman state [relative, velocity] and its covariance (row-major).
  std::array<float, 6> kf_state{};
  std::array<float, 36> kf_cov{};
  std::array<float, kMaxTimespan> speed_history{};  // ring buffer
  int history_count = 0;
  int history_head = 0;
};

struct TrackerState {
  std::vector<Track> tracks;
  int next_id = 1;
  bool has_torso = false;
  Eigen::Vector3f torso{0, 0, 0};
};

class FeatureTracker {
 public:
  using Params = TrackingParams;

  FeatureTracker() { setParams({}); }
  explicit FeatureTracker(const Params& params) { setParams(params); }
  void setParams(const Params& params);
  void reset() { state_ = {}; }

  // Continues the tracks with this frame's features; `out` gets every live
  // track (measured or extrapolated), by id.
  void process(const FeatureSet& features, const CameraIntrinsics& camera, std::vector<Track>& out);

  const TrackerState& state() const { return state_; }
  TrackerState saveState() const { return state_; }
  void restoreState(const TrackerState& state) { state_ = state; }

 private:
  void load(const Track& t);
  void store(Track& t) const;
  void updateTemporal(Track& t, const CameraIntrinsics& camera) const;

  Params params_;
  TrackerState state_;
  cv::KalmanFilter kf_;  // corrects; the prediction is kalmanPredict6 on these copies of its matrices
  std::array<float, 36> transition_{}, process_noise_{};
  cv::Mat measurement_;
  HungarianSolver hungarian_;
  std::vector<double> cost_;
  std::vector<int> assignment_;
  std::vector<char> feature_used_;
};

}  // namespace opensf
