// Feature tracking: the Hungarian solver, gating, lifespan, Kalman smoothing,
// save/restore, and the whole pipeline's determinism.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include <opencv2/video/tracking.hpp>

#include "core/features/feature_tracker.h"
#include "core/features/hungarian.h"
#include "core/features/kalman_predict.h"
#include "core/pipeline/pipeline.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

const CameraIntrinsics kCamera = CameraIntrinsics::kinectV1(640, 480);

// Features at torso-relative x offsets (torso at (0, 0, 2)).
FeatureSet featuresAt(std::initializer_list<float> xs) {
  FeatureSet f;
  f.has_torso = true;
  f.torso = {0, 0, 2};
  for (float x : xs) {
    FeaturePoint p;
    p.position = {x, 0, 2};
    p.geodesic = std::abs(x);
    f.points.push_back(p);
  }
  return f;
}

int idNear(const std::vector<Track>& tracks, float x) {
  for (const Track& t : tracks)
    if (t.state == TrackState::Measured && std::abs(t.measured.x() - x) < 1e-4f) return t.id;
  return -1;
}

TEST(Hungarian, SolvesSmallProblemsOptimally) {
  HungarianSolver solver;
  std::vector<int> match;
  const std::vector<double> cost = {4, 1, 3,  //
                                    2, 0, 5,  //
                                    3, 2, 2};
  EXPECT_DOUBLE_EQ(solver.solve(cost, 3, 3, match), 5);  // 1 + 2 + 2
  EXPECT_EQ(match, (std::vector<int>{1, 0, 2}));
  // Rectangular: 2 rows, 3 columns.
  const std::vector<double> wide = {9, 1, 9,  //
                                    1, 2, 9};
  EXPECT_DOUBLE_EQ(solver.solve(wide, 2, 3, match), 2);
  EXPECT_EQ(match, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(solver.solve({}, 0, 0, match), 0);
}

TEST(Tracker, GlobalAssignmentWhereGreedySwapsOrLosesATrack) {
  // Tracks at 0 and 0.25. Next frame: features at 0.1 and -0.15. Greedy from
  // the first track takes 0.1 (nearest), leaving the second track nothing
  // within 0.3 m; the global optimum moves both by 0.15 and keeps both ids.
  FeatureTracker tracker;
  std::vector<Track> out;
  tracker.process(featuresAt({0.0f, 0.25f}), kCamera, out);
  const int a = idNear(out, 0.0f), b = idNear(out, 0.25f);
  ASSERT_NE(a, b);
  tracker.process(featuresAt({0.1f, -0.15f}), kCamera, out);
  EXPECT_EQ(idNear(out, -0.15f), a);
  EXPECT_EQ(idNear(out, 0.1f), b);
  EXPECT_EQ(out.size(), 2u);  // no new ids, nothing extrapolated
}

// Features that stand still, with the jitter a real map has, keep their ids:
// each track is corrected from its own prediction (one cv::KalmanFilter
// serves every track, and correct() reads statePre).
TEST(Tracker, StillFeaturesKeepTheirIdsForever) {
  FeatureTracker tracker;
  std::vector<Track> out;
  std::vector<int> ids;
  for (int frame = 0; frame < 40; ++frame) {
    const float jitter = (frame % 3 - 1) * 0.02f;
    tracker.process(featuresAt({-0.6f + jitter, 0.0f - jitter, 0.6f + jitter}), kCamera, out);
    const std::vector<int> now = {idNear(out, -0.6f + jitter), idNear(out, 0.0f - jitter), idNear(out, 0.6f + jitter)};
    if (frame == 0) ids = now;
    EXPECT_EQ(now, ids) << "frame " << frame;
    EXPECT_EQ(out.size(), 3u) << "frame " << frame;
  }
}

TEST(Tracker, LostTrackIsExtrapolatedThenRemovedOrPickedUp) {
  TrackingParams p;
  p.lifespan = 3;
  FeatureTracker tracker(p);
  std::vector<Track> out;
  tracker.process(featuresAt({0.5f, -0.5f}), kCamera, out);
  const int right = idNear(out, 0.5f);
  for (int i = 0; i < 3; ++i) {
    tracker.process(featuresAt({-0.5f}), kCamera, out);
    ASSERT_EQ(out.size(), 2u);
    const Track& lost = out[0].id == right ? out[0] : out[1];
    EXPECT_EQ(lost.state, TrackState::Extrapolated);
    EXPECT_EQ(lost.lost_frames, i + 1);
    EXPECT_NEAR(lost.position.x(), 0.5f, 0.01f);
  }
  tracker.process(featuresAt({0.52f, -0.5f}), kCamera, out);  // back within the lifespan
  EXPECT_EQ(idNear(out, 0.52f), right);
  for (int i = 0; i < 4; ++i) tracker.process(featuresAt({-0.5f}), kCamera, out);
  EXPECT_EQ(out.size(), 1u);  // gone after the lifespan
  tracker.process(featuresAt({0.5f, -0.5f}), kCamera, out);
  EXPECT_GT(idNear(out, 0.5f), right);  // a new id
}

TEST(Tracker, KalmanSmoothsAndMeasuresSpeed) {
  FeatureTracker tracker;
  std::vector<Track> out;
  for (int i = 0; i < 30; ++i) {
    const float noise = (i % 2 ? 0.01f : -0.01f);
    tracker.process(featuresAt({0.4f + noise}), kCamera, out);
  }
  ASSERT_EQ(out.size(), 1u);
  const Track& t = out[0];
  EXPECT_EQ(t.age, 30);
  EXPECT_NEAR(t.position.x(), 0.4f, 0.006f);  // inside the measurement noise
  EXPECT_TRUE(t.position.allFinite() && std::isfinite(t.mean_speed));
  EXPECT_LT(t.mean_speed, 0.01f);
  EXPECT_NEAR(t.summed_speed, t.mean_speed * 20, 1e-4);  // temp_timespan = 20
  EXPECT_NEAR(t.pixel.x, kCamera.project(t.position).x(), 1e-3);
}

// kalmanPredict6 replaces cv::KalmanFilter::predict in the tracker: it must
// give OpenCV's floats exactly (the tracks are compared byte for byte), for
// the tracker's matrices and for any others, over values of every size and
// sign (zeros of both signs included).
TEST(Tracker, KalmanPredictGivesOpenCVsFloatsBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> exponent(-9.0f, 2.0f), unit(0.0f, 1.0f);
  const auto value = [&] {
    const float r = unit(rng);
    if (r < 0.1f) return 0.0f;
    if (r < 0.15f) return -0.0f;
    return (unit(rng) < 0.5f ? -1.0f : 1.0f) * std::pow(10.0f, exponent(rng));
  };
  cv::KalmanFilter kf(6, 3, 0, CV_32F);
  int mismatches = 0;
  for (int round = 0; round < 20000; ++round) {
    if (round % 1000 == 0) {
      if (round < 10000) {  // the tracker's: constant velocity, Q = q I
        cv::setIdentity(kf.transitionMatrix);
        for (int i = 0; i < 3; ++i) kf.transitionMatrix.at<float>(i, i + 3) = 1.0f;
        cv::setIdentity(kf.processNoiseCov, cv::Scalar::all(std::pow(10.0, -1.0 - round / 1000)));
      } else {  // any
        for (int i = 0; i < 36; ++i) {
          kf.transitionMatrix.ptr<float>(0)[i] = value();
          kf.processNoiseCov.ptr<float>(0)[i] = value();
        }
      }
    }
    KalmanMatrix6 a, q, p;
    KalmanState6 x;
    std::memcpy(a.data(), kf.transitionMatrix.ptr<float>(0), sizeof a);
    std::memcpy(q.data(), kf.processNoiseCov.ptr<float>(0), sizeof q);
    for (float& v : x) v = value();
    for (float& v : p) v = value();
    std::memcpy(kf.statePost.ptr<float>(0), x.data(), sizeof x);
    std::memcpy(kf.errorCovPost.ptr<float>(0), p.data(), sizeof p);
    kf.predict();
    kalmanPredict6(a, q, x, p);
    mismatches += std::memcmp(kf.statePost.ptr<float>(0), x.data(), sizeof x) != 0 ||
                  std::memcmp(kf.statePre.ptr<float>(0), x.data(), sizeof x) != 0 ||
                  std::memcmp(kf.errorCovPost.ptr<float>(0), p.data(), sizeof p) != 0 ||
                  std::memcmp(kf.errorCovPre.ptr<float>(0), p.data(), sizeof p) != 0;
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(Tracker, NoTorsoNoFeaturesNoCrash) {
  FeatureTracker tracker;
  std::vector<Track> out;
  tracker.process(FeatureSet{}, kCamera, out);
  EXPECT_TRUE(out.empty());
  tracker.process(featuresAt({0.3f}), kCamera, out);
  tracker.process(FeatureSet{}, kCamera, out);  // the user left: extrapolated
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].state, TrackState::Extrapolated);
}

TEST(Tracker, SaveRestoreIsDeterministic) {
  FeatureTracker tracker;
  std::vector<Track> a, b;
  tracker.process(featuresAt({0.3f, -0.3f}), kCamera, a);
  tracker.process(featuresAt({0.32f, -0.29f}), kCamera, a);
  const TrackerState state = tracker.saveState();
  tracker.process(featuresAt({0.35f, -0.27f, 0.0f}), kCamera, a);
  tracker.process(featuresAt({0.9f}), kCamera, b);
  tracker.restoreState(state);
  tracker.process(featuresAt({0.35f, -0.27f, 0.0f}), kCamera, b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].position, b[i].position);  // bit for bit
    EXPECT_EQ(a[i].kf_cov, b[i].kf_cov);
  }
}

cv::Mat1w plusAt(int dx) {
  cv::Mat1w d(480, 640, std::uint16_t{0});
  d(cv::Rect(160 + dx, 220, 320, 40)).setTo(2000);
  d(cv::Rect(300 + dx, 80, 40, 320)).setTo(2000);
  return d;
}

TEST(Pipeline, SaveRestoreReprocessesAFrameIdentically) {
  Pipeline pipeline(ParamSet{}, kCamera);
  FrameResult r1, r2;
  Frame frame;
  frame.depth = cv::Mat1w(480, 640, std::uint16_t{0});
  pipeline.process(frame, r1);
  for (int i = 0; i < 3; ++i) {
    frame.depth = plusAt(4 * i);
    frame.index = i + 1;
    pipeline.process(frame, r1);
  }
  ASSERT_GE(r1.tracks.size(), 4u);
  EXPECT_GE(r1.features.points.size(), 4u);
  const PipelineState state = pipeline.saveState();
  frame.depth = plusAt(14);
  pipeline.process(frame, r1);
  pipeline.restoreState(state);
  pipeline.process(frame, r2);
  ASSERT_EQ(r1.tracks.size(), r2.tracks.size());
  for (std::size_t i = 0; i < r1.tracks.size(); ++i) {
    EXPECT_EQ(r1.tracks[i].id, r2.tracks[i].id);
    EXPECT_EQ(r1.tracks[i].position, r2.tracks[i].position);
  }
  EXPECT_EQ(cv::norm(r1.segment.user_map, r2.segment.user_map, cv::NORM_INF), 0);
  EXPECT_GT(r1.times.total_ms, 0);
}

TEST(Pipeline, EmptyFrameDoesNotBreak) {
  Pipeline pipeline(ParamSet{}, kCamera);
  FrameResult r;
  Frame frame;
  pipeline.process(frame, r);
  EXPECT_EQ(r.segment.user_pixels, 0);
  EXPECT_TRUE(r.features.points.empty());
  EXPECT_TRUE(r.tracks.empty());
}

}  // namespace
}  // namespace opensf
