// Hands followed through a crossing (core/fitting/hand_crossing.h) on
// hand-made hand tracks: facing the camera, the person's right is -x.
#include <gtest/gtest.h>

#include "core/fitting/hand_crossing.h"

namespace opensf {
namespace {

using Role = FeatureRole;

const Eigen::Vector3d kTorso(0, 0, 2);
const Eigen::Vector3d kRight(-1, 0, 0);

Track hand(int id, float x) {
  Track t;
  t.id = id;
  t.position = Eigen::Vector3f(x, -0.2f, 1.75f);  // in front of the chest
  return t;
}

// Runs the two hand tracks through `left_x` and `right_x` (the left label's
// and the right label's track, per frame); returns the labels at the end.
TrackLabels follow(const std::vector<float>& left_x, const std::vector<float>& right_x, HandCrossingState& state,
                   bool facing_camera = true) {
  TrackLabels labels = {{1, Role::LeftHand}, {2, Role::RightHand}};
  for (std::size_t i = 0; i < left_x.size(); ++i) {
    // The ids stay on their tracks; the labels may move between them.
    const std::vector<Track> tracks = {hand(1, left_x[i]), hand(2, right_x[i])};
    followHandCrossing(state, labels, tracks, kTorso, kRight, 1.0, facing_camera);
  }
  return labels;
}

Role roleOf(const TrackLabels& labels, int id) {
  for (const auto& [i, r] : labels)
    if (i == id) return r;
  return Role::None;
}

// synthetic:cross_arms: the hands close in, meet, and each id comes back on
// its own side while the hands went on across: the labels change tracks.
TEST(HandCrossing, HandsThatMeetAndComeBackOnTheirSidesPassed) {
  HandCrossingState state;
  const TrackLabels labels = follow({0.17f, 0.10f, 0.04f, 0.0f, 0.05f, 0.11f, 0.16f},
                                    {-0.15f, -0.10f, -0.07f, -0.05f, -0.05f, -0.13f, -0.16f}, state);
  EXPECT_EQ(roleOf(labels, 1), Role::RightHand);
  EXPECT_EQ(roleOf(labels, 2), Role::LeftHand);
  EXPECT_TRUE(state.crossed);

  // Uncrossing, the same way back: the labels return.
  TrackLabels back = labels;
  for (const float x : {0.15f, 0.09f, 0.04f, 0.02f, 0.07f, 0.14f, 0.2f}) {
    const std::vector<Track> tracks = {hand(1, x), hand(2, -x - 0.01f)};
    followHandCrossing(state, back, tracks, kTorso, kRight, 1.0, true);
  }
  EXPECT_EQ(roleOf(back, 1), Role::LeftHand);
  EXPECT_EQ(roleOf(back, 2), Role::RightHand);
  EXPECT_FALSE(state.crossed);
}

// Where the tracks themselves go on across, the labels are right already.
TEST(HandCrossing, TracksThatPassKeepTheirLabels) {
  HandCrossingState state;
  const TrackLabels labels = follow({0.17f, 0.10f, 0.04f, 0.0f, -0.05f, -0.11f}, {-0.17f, -0.10f, -0.04f, 0.0f, 0.05f, 0.11f},
                                    state);
  EXPECT_EQ(roleOf(labels, 1), Role::LeftHand);
  EXPECT_TRUE(state.crossed);
}

// Hands drifting together slowly, or seen side-on, are not taken to pass.
TEST(HandCrossing, SlowDriftOrSideOnChangesNothing) {
  std::vector<float> left, right;
  // The gap closes from 0.2 to 0.1 m in 13 frames.
  for (int i = 0; i <= 40; ++i) left.push_back(0.19f - 0.15f * static_cast<float>(i) / 40);
  for (int i = 0; i <= 40; ++i) right.push_back(-left[static_cast<std::size_t>(i)] + 0.02f);
  for (int i = 0; i < 6; ++i) left.push_back(0.04f + 0.03f * static_cast<float>(i)), right.push_back(-0.04f - 0.03f * static_cast<float>(i));
  HandCrossingState slow;
  EXPECT_EQ(roleOf(follow(left, right, slow), 1), Role::LeftHand);
  EXPECT_FALSE(slow.crossed);

  HandCrossingState side_on;
  EXPECT_EQ(roleOf(follow({0.17f, 0.10f, 0.04f, 0.0f, 0.05f, 0.11f, 0.16f},
                          {-0.15f, -0.10f, -0.07f, -0.05f, -0.05f, -0.13f, -0.16f}, side_on, false),
                   1),
            Role::LeftHand);
  EXPECT_FALSE(side_on.crossed);
}

}  // namespace
}  // namespace opensf
