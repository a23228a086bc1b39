// Joint scoring: a perfect tracker scores zero, a shifted one its shift.
#include <gtest/gtest.h>

#include "core/eval/feature_scoring.h"
#include "core/eval/joint_scoring.h"
#include "core/sources/source_factory.h"
#include "core/util/median.h"

namespace opensf {
namespace {

// Ground truth fed back as the tracked skeleton, moved by `shift`.
SkeletonResult fromTruth(const GroundTruth& truth, const Eigen::Vector3f& shift) {
  SkeletonResult s;
  s.fitted = true;
  for (const auto& j : truth.joints) {
    SkeletonJoint sj;
    sj.name = j.name;  // the truth outlives the skeleton in this test
    sj.position = j.position + shift;
    sj.state = JointState::Tracked;
    s.joints.push_back(sj);
  }
  return s;
}

EvalSummary scoreClip(const Eigen::Vector3f& shift) {
  auto source = openSource("synthetic:wave_left", ParamSet{});
  JointScorer scorer;
  Frame frame;
  while (source->read(frame)) scorer.add(frame.index, fromTruth(*frame.truth, shift), *frame.truth);
  return scorer.summary();
}

// The one median every report uses: the middle value, the mean of the two
// middle values for an even count, 0 for none.
TEST(Median, MiddleValueOrMeanOfTheTwoMiddleOnes) {
  EXPECT_EQ(median(std::vector<double>{}), 0.0);
  EXPECT_EQ(median(std::vector<double>{3, 1, 2}), 2.0);
  EXPECT_EQ(median(std::vector<float>{4, 1, 3, 2}), 2.5);
  EXPECT_EQ(median(std::vector<int>{7}), 7.0);
}

TEST(JointScoring, PerfectTrackerScoresZero) {
  const EvalSummary e = scoreClip({0, 0, 0});
  EXPECT_GT(e.overall.visible, 1000);
  EXPECT_EQ(e.overall.meanError(), 0.0);
  EXPECT_EQ(e.overall.within5(), 1.0);
  EXPECT_EQ(e.overall.detectionRate(), 1.0);
  EXPECT_EQ(e.overall.swaps, 0);
  EXPECT_GE(e.first_full_skeleton, 1);  // frame 0 is the empty room
}

TEST(JointScoring, ShiftedTrackerScoresItsShift) {
  const EvalSummary e = scoreClip({0.06f, 0, 0.08f});  // 10 cm
  EXPECT_NEAR(e.overall.meanError(), 0.10, 1e-6);
  EXPECT_NEAR(e.overall.medianError(), 0.10, 1e-6);
  EXPECT_EQ(e.overall.within5(), 0.0);
  for (const auto& j : e.joints) EXPECT_NEAR(j.meanError(), 0.10, 1e-6) << j.name;
}

TEST(JointScoring, NotTrackedJointsAreMissesNotErrors) {
  auto source = openSource("synthetic:wave_left", ParamSet{});
  Frame frame;
  for (int i = 0; i < 120; ++i) source->read(frame);  // the person has walked in
  SkeletonResult s = fromTruth(*frame.truth, {0, 0, 0});
  for (auto& j : s.joints) j.state = JointState::NotTracked;
  JointScorer scorer;
  scorer.add(frame.index, s, *frame.truth);
  const EvalSummary e = scorer.summary();
  EXPECT_GT(e.overall.visible, 0);
  EXPECT_EQ(e.overall.detected, 0);
  EXPECT_EQ(e.overall.within10(), 0.0);
  EXPECT_EQ(e.first_full_skeleton, -1);
}

// Feature scoring on hand-made frames: one extremity, features and tracks given.
GroundTruth oneExtremity(bool visible) {
  GroundTruth truth;
  truth.extremities.push_back({.name = "left_hand_tip", .position = {0.5f, 0, 2}, .visible = visible});
  return truth;
}

// A frame with one feature at `at` and a track `id` measured on it.
void addFrame(FeatureScorer& scorer, std::int64_t index, const Eigen::Vector3f& at, int id, bool visible = true) {
  FeatureSet features;
  features.points.push_back({});
  features.points.back().position = at;
  Track track;
  track.id = id;
  track.feature = 0;
  scorer.add(index, features, {track}, oneExtremity(visible));
}

TEST(FeatureScoring, WithinTenCentimetresAndTheIdsThatServed) {
  const Eigen::Vector3f tip(0.5f, 0, 2);
  FeatureScorer scorer;
  addFrame(scorer, 0, tip, 1);
  addFrame(scorer, 1, tip + Eigen::Vector3f(0, 0.09f, 0), 1);
  addFrame(scorer, 2, tip + Eigen::Vector3f(0, 0.11f, 0), 1);  // too far: a miss, no id
  addFrame(scorer, 3, tip, 2);                                  // another id in the same run
  addFrame(scorer, 4, tip, 2, /*visible=*/false);               // occluded: not scored, ends the run
  addFrame(scorer, 5, tip, 3);                                  // a new id after the occlusion is no change
  addFrame(scorer, 6, tip, 3);
  const FeatureEvalSummary e = scorer.summary();
  ASSERT_EQ(e.extremities.size(), 1u);
  const ExtremityScore& s = e.extremities[0];
  EXPECT_EQ(s.visible, 6);
  EXPECT_EQ(s.within, 5);
  EXPECT_EQ(s.missed, std::vector<std::int64_t>{2});
  EXPECT_EQ(s.runs, 2);
  EXPECT_EQ(s.distinct_ids, 3);
  EXPECT_EQ(s.id_changes, 1);
  EXPECT_NEAR(s.medianNearest(), 0.0, 1e-6);
  EXPECT_EQ(e.overall.within, 5);
}

TEST(FeatureScoring, NoFeatureIsAMiss) {
  FeatureScorer scorer;
  scorer.add(0, FeatureSet{}, {}, oneExtremity(true));
  const ExtremityScore s = scorer.summary().extremities.at(0);
  EXPECT_EQ(s.visible, 1);
  EXPECT_EQ(s.within, 0);
  EXPECT_TRUE(s.nearest.empty());
}

}  // namespace
}  // namespace opensf
