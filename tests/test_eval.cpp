// Joint scoring: a perfect tracker scores zero, a shifted one its shift.
#include <gtest/gtest.h>

#include "core/eval/joint_scoring.h"
#include "core/sources/source_factory.h"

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

}  // namespace
}  // namespace opensf
