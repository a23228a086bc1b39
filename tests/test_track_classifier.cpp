// The classifier's verdicts on hand-made tracks: for each reason a track gets
// or misses a role, the verdict names the check and the numbers it compared,
// and recording the verdicts changes no decision.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/fitting/skeleton_fitter.h"
#include "core/fitting/skeleton_model.h"
#include "core/fitting/track_classifier.h"

namespace opensf {
namespace {

using R = VerdictReason;
using Role = FeatureRole;

const Eigen::Vector3f kTorso(0, 0, 2);
const Eigen::Vector3d kFacingCamera(0, 0, -1);

// A measured track `relative` to the torso (camera frame: y down, so above
// the torso is y < 0; facing the camera the person's right is -x).
Track track(int id, Eigen::Vector3f relative, int age = 20, float geodesic = 0.2f) {
  Track t;
  t.id = id;
  t.age = age;
  t.measured_frames = age;
  t.relative = relative;
  t.position = kTorso + relative;
  t.geodesic = geodesic;
  return t;
}

FeatureSet torsoOnly() {
  FeatureSet f;
  f.has_torso = true;
  f.torso = kTorso;
  return f;
}

struct Classified {
  TrackLabels labels;
  std::vector<TrackVerdict> verdicts;
  const RoleCheck& check(int id, Role role) const {
    for (const auto& v : verdicts)
      if (v.track_id == id) return v.check(role);
    throw std::runtime_error("no verdict for track " + std::to_string(id));
  }
  const TrackVerdict& verdict(int id) const {
    for (const auto& v : verdicts)
      if (v.track_id == id) return v;
    throw std::runtime_error("no verdict for track " + std::to_string(id));
  }
};

TrackClassifier classifier(bool by_motion = false) {
  TrackClassifier c;
  c.setParams({.classifiers = {}, .by_motion = by_motion, .min_limb_geodesic = 0.35});
  return c;
}

// Classifies with and without verdicts: the labels must agree.
Classified classify(const TrackClassifier& c, const std::string_view model, const std::vector<Track>& tracks,
             const FeatureSet& features = torsoOnly(), TrackLabels labels = {}, const ClassifierCues& cues = {},
             const Eigen::Vector3d& facing = kFacingCamera) {
  const std::vector<FeatureRole> roles = skeletonModel(model).roles();
  TrackLabels without = labels;
  c.classify(roles, features, tracks, 1.0, facing, without, nullptr, cues);
  Classified run{std::move(labels), {}};
  c.classify(roles, features, tracks, 1.0, facing, run.labels, &run.verdicts, cues);
  EXPECT_EQ(run.labels, without) << "recording the verdicts changed a decision";
  EXPECT_EQ(run.verdicts.size(), tracks.size());
  return run;
}

TEST(TrackVerdicts, HeadAndHandsChosenAndWhyTheOthersWereNot) {
  const std::vector<Track> tracks = {
      track(1, {0, -0.5f, 0.05f}),                      // the head: nearest in XZ above the torso
      track(2, {0.15f, -0.4f, 0}),                      // above too, but further in XZ
      track(3, {-0.6f, -0.1f, 0}, 20, 0.7f),            // the person's right, far along the body
      track(4, {0.2f, 0.1f, 0}, 20, 0.21f),             // left side, too near the centre
      track(5, {0.5f, -0.1f, 0}, 3, 0.8f),              // left side, too young
      track(6, {0.0f, 0.6f, 0}),                        // well below the torso
  };
  const Classified run = classify(classifier(), "upper", tracks);

  EXPECT_EQ(run.verdict(1).role, Role::Head);
  const RoleCheck& head = run.check(1, Role::Head);
  EXPECT_EQ(head.reason, R::Chosen);
  EXPECT_EQ(head.ranking, VerdictRanking::NearestInXZ);
  EXPECT_NEAR(head.value, 0.05, 1e-6);
  EXPECT_NEAR(head.limit, 0.25, 1e-6);  // 2.5 x head_max_xz_distance without the motion rule

  const RoleCheck& second = run.check(2, Role::Head);
  EXPECT_EQ(second.reason, R::Outranked);
  EXPECT_EQ(second.other, 1);
  EXPECT_NEAR(second.value, 0.15, 1e-6);
  EXPECT_NEAR(second.limit, 0.05, 1e-6);  // the winner's

  EXPECT_EQ(run.verdict(3).role, Role::RightHand);
  EXPECT_EQ(run.check(3, Role::RightHand).reason, R::Chosen);
  EXPECT_NEAR(run.check(3, Role::RightHand).value, 0.7, 1e-6);
  EXPECT_EQ(run.check(3, Role::LeftHand).reason, R::WrongSide);
  EXPECT_EQ(run.check(1, Role::LeftHand).reason, R::LabelledOther);  // the head is not a hand

  const RoleCheck& near = run.check(4, Role::LeftHand);
  EXPECT_EQ(near.reason, R::NearCentre);
  EXPECT_NEAR(near.value, 0.21, 1e-6);
  EXPECT_NEAR(near.limit, 0.35, 1e-6);
  EXPECT_EQ(run.check(4, Role::RightHand).reason, R::WrongSide);
  EXPECT_NEAR(run.check(4, Role::RightHand).value, -0.2, 1e-6);  // 0.2 m to the person's left
  EXPECT_EQ(run.verdict(4).role, Role::None);
  EXPECT_EQ(run.verdict(4).summaryRole(), Role::LeftHand);  // got furthest there

  const RoleCheck& young = run.check(5, Role::LeftHand);
  EXPECT_EQ(young.reason, R::TooYoung);
  EXPECT_EQ(young.value, 3);
  EXPECT_EQ(young.limit, 5);

  EXPECT_EQ(run.check(6, Role::Head).reason, R::NotAboveTorso);
  EXPECT_NEAR(run.check(6, Role::Head).value, -0.6, 1e-6);
  EXPECT_EQ(run.check(6, Role::LeftHand).reason, R::TooLow);
  EXPECT_NEAR(run.check(6, Role::LeftHand).value, 0.6, 1e-6);
  EXPECT_NEAR(run.check(6, Role::LeftHand).limit, 0.3, 1e-6);

  // The model has no feet.
  EXPECT_EQ(run.check(1, Role::LeftFoot).reason, R::NotChecked);
}

TEST(TrackVerdicts, WrongSideForTheLeftHand) {
  // Only a right-side hand: the left hand's check stops at the side.
  const Classified run = classify(classifier(), "upper", {track(1, {0, -0.5f, 0}), track(2, {-0.6f, -0.1f, 0}, 20, 0.7f)});
  // Left is decided first, so track 2 was free then and failed on the side.
  const RoleCheck& left = run.check(2, Role::LeftHand);
  EXPECT_EQ(left.reason, R::WrongSide);
  EXPECT_NEAR(left.value, 0.6, 1e-6);  // 0.6 m to the person's right
  EXPECT_EQ(run.verdict(2).role, Role::RightHand);
  EXPECT_EQ(run.verdict(2).summaryRole(), Role::RightHand);
}

TEST(TrackVerdicts, ExtrapolatedTooFastAndFarInXZ) {
  Track gone = track(1, {0, -0.5f, 0});
  gone.state = TrackState::Extrapolated;
  Track fast = track(2, {0.02f, -0.45f, 0});
  fast.mean_speed = 0.5f;
  const Track wide = track(3, {0.3f, -0.45f, 0}, 20, 0.1f);
  const Classified run = classify(classifier(), "upper", {gone, fast, wide});
  EXPECT_EQ(run.check(1, Role::Head).reason, R::Extrapolated);
  EXPECT_EQ(run.check(1, Role::LeftHand).reason, R::WaitsForHead);  // no head: hands not looked at
  EXPECT_EQ(run.verdict(1).summaryRole(), Role::LeftHand);
  EXPECT_EQ(run.check(2, Role::Head).reason, R::TooFast);
  EXPECT_NEAR(run.check(2, Role::Head).value, 0.5, 1e-6);
  EXPECT_NEAR(run.check(2, Role::Head).limit, 0.2, 1e-6);
  EXPECT_EQ(run.check(3, Role::Head).reason, R::TooFarXZ);
  EXPECT_NEAR(run.check(3, Role::Head).value, 0.3, 1e-6);
  EXPECT_NEAR(run.check(3, Role::Head).limit, 0.25, 1e-6);
  EXPECT_TRUE(run.labels.empty());
}

TEST(TrackVerdicts, KeptLabelsAndTakenRoles) {
  const std::vector<Track> tracks = {track(1, {0, -0.5f, 0}), track(2, {0.01f, -0.48f, 0})};
  const Classified first = classify(classifier(), "upper", tracks);
  ASSERT_EQ(first.verdict(1).role, Role::Head);
  const Classified second = classify(classifier(), "upper", tracks, torsoOnly(), first.labels);
  EXPECT_EQ(second.check(1, Role::Head).reason, R::Kept);
  EXPECT_EQ(second.verdict(1).role, Role::Head);
  EXPECT_EQ(second.check(2, Role::Head).reason, R::RoleTaken);
  EXPECT_EQ(second.check(2, Role::Head).other, 1);
}

TEST(TrackVerdicts, NoTorsoClassifiesNothing) {
  FeatureSet none;
  const Classified run = classify(classifier(), "upper", {track(1, {0, -0.5f, 0})}, none);
  EXPECT_EQ(run.check(1, Role::Head).reason, R::NoTorso);
  EXPECT_EQ(run.check(1, Role::RightHand).reason, R::NoTorso);
  EXPECT_EQ(run.verdict(1).role, Role::None);
}

TEST(TrackVerdicts, FeetBeneathTheTorsoLowestChosen) {
  const std::vector<Track> tracks = {
      track(1, {0.15f, 0.9f, 0}),   // the person's left, lowest
      track(2, {0.15f, 0.6f, 0}),   // left, higher
      track(3, {0.15f, 0.1f, 0}),   // not beneath the torso enough
  };
  const Classified run = classify(classifier(), "lower", tracks);
  EXPECT_EQ(run.check(1, Role::LeftFoot).reason, R::Chosen);
  EXPECT_EQ(run.check(1, Role::LeftFoot).ranking, VerdictRanking::Lowest);
  EXPECT_EQ(run.check(2, Role::LeftFoot).reason, R::Outranked);
  EXPECT_EQ(run.check(2, Role::LeftFoot).other, 1);
  EXPECT_EQ(run.check(2, Role::RightFoot).reason, R::WrongSide);
  EXPECT_EQ(run.check(3, Role::LeftFoot).reason, R::NotBelowTorso);
  EXPECT_NEAR(run.check(3, Role::LeftFoot).value, 0.1, 1e-6);
  EXPECT_NEAR(run.check(3, Role::LeftFoot).limit, 0.3, 1e-6);
}

TEST(TrackVerdicts, MotionRuleSaysTooSlow) {
  Track head = track(1, {0, -0.5f, 0});
  Track still = track(2, {-0.6f, -0.1f, 0}, 20, 0.7f);
  still.summed_speed = 0.01f;
  const Classified run = classify(classifier(true), "upper", {head, still});
  EXPECT_EQ(run.check(1, Role::Head).reason, R::Chosen);
  EXPECT_EQ(run.check(1, Role::Head).ranking, VerdictRanking::HighestAboveTorso);
  EXPECT_EQ(run.check(2, Role::RightHand).reason, R::TooSlow);
  EXPECT_NEAR(run.check(2, Role::RightHand).value, 0.01, 1e-6);
  EXPECT_NEAR(run.check(2, Role::RightHand).limit, 0.05, 1e-6);

  Track end = track(3, {0, -0.3f, 0}, 20, 0.6f);
  end.summed_speed = 1;
  end.speed = 0.01f;
  const Classified manipulator = classify(classifier(true), "manipulator", {end});
  EXPECT_EQ(manipulator.check(3, Role::Effector).reason, R::TooSlowNow);
  EXPECT_NEAR(manipulator.check(3, Role::Effector).limit, 0.08, 1e-6);
}

TEST(TrackVerdicts, AHandLabelThatGivesWaySaysWhyOnItsNewCheck) {
  // Facing the camera, the person's left is +x. Track 2 holds the left hand
  // but lies 0.2 m to the person's right; track 3 waits free on the left.
  const std::vector<Track> tracks = {track(1, {0, -0.5f, 0}), track(2, {-0.2f, -0.1f, 0}, 20, 0.5f),
                                     track(3, {0.5f, -0.1f, 0}, 20, 0.7f)};
  const Classified run =
      classify(classifier(), "upper", tracks, torsoOnly(), {{1, Role::Head}, {2, Role::LeftHand}});
  EXPECT_EQ(run.check(1, Role::Head).reason, R::Kept);
  EXPECT_EQ(run.verdict(3).role, Role::LeftHand);
  EXPECT_EQ(run.check(3, Role::LeftHand).reason, R::Chosen);
  const RoleCheck& gave = run.check(2, Role::LeftHand);
  EXPECT_EQ(gave.reason, R::WrongSide);
  EXPECT_NEAR(gave.value, 0.2, 1e-6);  // to the person's right
  EXPECT_EQ(run.verdict(2).role, Role::RightHand);
}

TEST(TrackVerdicts, TheVectorIsReusedFrameToFrame) {
  const std::vector<Track> tracks = {track(1, {0, -0.5f, 0}), track(2, {0.5f, -0.1f, 0})};
  const TrackClassifier c = classifier();
  const std::vector<FeatureRole> roles = skeletonModel("upper").roles();
  TrackLabels labels;
  std::vector<TrackVerdict> verdicts;
  c.classify(roles, torsoOnly(), tracks, 1.0, kFacingCamera, labels, &verdicts);
  const TrackVerdict* storage = verdicts.data();
  for (int frame = 0; frame < 5; ++frame) c.classify(roles, torsoOnly(), tracks, 1.0, kFacingCamera, labels, &verdicts);
  EXPECT_EQ(verdicts.data(), storage);
  EXPECT_EQ(verdicts.size(), 2u);
}

Role roleOf(const TrackLabels& labels, int id) {
  for (const auto& [track, role] : labels)
    if (track == id) return role;
  return Role::None;
}

TrackLabels hands(const std::vector<Track>& tracks, TrackLabels labels) {
  return classify(classifier(), "simple", tracks, torsoOnly(), std::move(labels)).labels;
}

// A label given while the hands were crossed sits on the other hand once
// they part (synthetic:cross_arms, frame 200): it gives way to the free hand
// waiting on its side. Crossed hands with no free hand keep their labels.
TEST(HandLabels, AHandLabelAcrossTheBodyGivesWayToTheHandOnItsSide) {
  const Track head = track(9, {0, -0.7f, 0}), left_hand_labelled_right = track(1, {0.25f, 0.2f, 0}, 30, 1.0f);
  const Track free_right_hand = track(2, {-0.25f, 0.2f, 0}, 30, 1.0f);
  const TrackLabels before = {{9, Role::Head}, {1, Role::RightHand}};
  const TrackLabels after = hands({head, left_hand_labelled_right, free_right_hand}, before);
  EXPECT_EQ(roleOf(after, 2), Role::RightHand);
  EXPECT_EQ(roleOf(after, 1), Role::LeftHand);

  const TrackLabels crossed = {{9, Role::Head}, {1, Role::RightHand}, {2, Role::LeftHand}};
  EXPECT_EQ(hands({head, left_hand_labelled_right, free_right_hand}, crossed), crossed);
  // Across by less than the margin (hands together in front): kept.
  EXPECT_EQ(roleOf(hands({head, track(1, {0.05f, 0.2f, 0}, 30, 1.0f), free_right_hand}, before), 1), Role::RightHand);
}

// A label on the shoulder's bump (taken while the hand lay against the body)
// gives way to a free track on the same side much farther along the body:
// the hand hanging free. A track only a little farther does not take it.
TEST(HandLabels, AHandLabelGivesWayToAFreeTrackMuchFartherAlongTheBody) {
  const Track head = track(9, {0, -0.7f, 0}), shoulder = track(1, {0.2f, -0.45f, 0}, 30, 0.66f);
  const TrackLabels before = {{9, Role::Head}, {1, Role::LeftHand}};
  EXPECT_EQ(roleOf(hands({head, shoulder, track(2, {0.28f, 0.25f, 0}, 30, 1.1f)}, before), 2), Role::LeftHand);
  EXPECT_EQ(hands({head, shoulder, track(2, {0.28f, 0.25f, 0}, 30, 0.8f)}, before), before);
}

// A label given walking in side-on stays on a lost track near the body while
// the hand swings free (synthetic:still, frames 88-97: the left hand 15-44 cm
// off). A lost hand's label gives way to a free hand clearly on its side and
// much farther along the body; to one that is only on its side (the hands
// after a turn) or only farther, it does not.
TEST(HandLabels, ALostHandsLabelGivesWayOnlyToAHandClearlyOnItsSideAndFarther) {
  Track lost = track(1, {0.1f, -0.2f, 0}, 30, 0.78f);
  lost.state = TrackState::Extrapolated;
  lost.lost_frames = 3;
  const Track head = track(9, {0, -0.7f, 0});
  const TrackLabels before = {{9, Role::Head}, {1, Role::LeftHand}};
  EXPECT_EQ(roleOf(hands({head, lost, track(2, {0.32f, 0.18f, 0}, 30, 1.28f)}, before), 2), Role::LeftHand);
  EXPECT_EQ(hands({head, lost, track(2, {0.32f, 0.18f, 0}, 30, 0.9f)}, before), before);
  EXPECT_EQ(hands({head, lost, track(2, {0.06f, 0.18f, 0}, 30, 1.28f)}, before), before);
}

// A hand that jumps farther than the search radius (the real stills played
// one after another) leaves its label on a lost track and comes back as a
// new one. The label moves on to it once it is old enough, without waiting
// for the lost track to expire: a hand born since the loss, clearly on its
// side as the fit faces and as if facing the camera, about as far along the
// body. Not to a track older than the loss, nor to one clearly on its side
// only as the fit sees it (turned round; yawed, the hand far in front) or
// only as the camera sees it (yawed the other way).
TEST(HandLabels, ALostHandsLabelMovesOnToAHandBornSinceOnItsSide) {
  Track lost = track(1, {0.42f, -0.45f, -0.2f}, 30, 0.84f);
  lost.state = TrackState::Extrapolated;
  lost.lost_frames = 5;
  const Track head = track(9, {0, -0.7f, 0});
  const TrackLabels before = {{9, Role::Head}, {1, Role::LeftHand}};
  const Track reborn = track(2, {0.25f, -0.1f, -0.3f}, 5, 0.86f);
  const Classified moved = classify(classifier(), "simple", {head, lost, reborn}, torsoOnly(), before);
  EXPECT_EQ(roleOf(moved.labels, 2), Role::LeftHand);
  EXPECT_EQ(roleOf(moved.labels, 1), Role::None);
  EXPECT_EQ(moved.check(2, Role::LeftHand).reason, VerdictReason::Chosen);
  EXPECT_EQ(moved.check(2, Role::LeftHand).ranking, VerdictRanking::TookLostLabel);
  EXPECT_EQ(moved.check(2, Role::LeftHand).other, 1);
  EXPECT_EQ(moved.check(1, Role::LeftHand).reason, VerdictReason::RoleTaken);
  EXPECT_EQ(moved.check(1, Role::LeftHand).other, 2);

  const Track older = track(2, {0.25f, -0.1f, -0.3f}, 6, 0.86f);
  EXPECT_EQ(hands({head, lost, older}, before), before);
  EXPECT_EQ(hands({head, lost, track(2, {0.25f, -0.1f, -0.3f}, 5, 0.6f)}, before), before);  // nearer the centre
  // Fitted with the back to the camera, one clearly on the left as the fit
  // faces lies on the right facing the camera.
  const Track across_the_camera = track(2, {-0.25f, -0.1f, -0.3f}, 5, 0.86f);
  EXPECT_EQ(classify(classifier(), "simple", {head, lost, across_the_camera}, torsoOnly(), before, {}, {0, 0, 1}).labels,
            before);
  // Fitted 40 degrees round, a hand 5 cm left of the torso and 0.4 m in
  // front lies clearly on the left as the fit faces, not facing the camera.
  const double yaw = 40 * std::numbers::pi / 180;
  const Eigen::Vector3d yawed(-std::sin(yaw), 0, -std::cos(yaw));
  const Track in_front = track(2, {0.05f, -0.1f, -0.4f}, 5, 0.86f);
  EXPECT_EQ(classify(classifier(), "simple", {head, lost, in_front}, torsoOnly(), before, {}, yawed).labels, before);
  EXPECT_EQ(roleOf(classify(classifier(), "simple", {head, lost, reborn}, torsoOnly(), before, {}, yawed).labels, 2),
            Role::LeftHand);
  // Fitted 40 degrees the other way, one 25 cm left and 0.2 m in front lies
  // clearly left facing the camera, only 6 cm left as the fit faces.
  const Eigen::Vector3d other_way(std::sin(yaw), 0, -std::cos(yaw));
  const Track barely = track(2, {0.25f, -0.1f, -0.2f}, 5, 0.86f);
  EXPECT_EQ(classify(classifier(), "simple", {head, lost, barely}, torsoOnly(), before, {}, other_way).labels, before);
}

// With a wider tracking.search_radius the tracker can move a hand's id to a
// foot: a hand label on a track far below the hands' height limit is dropped.
TEST(HandLabels, AHandLabelOnAFootIsDropped) {
  const Track head = track(9, {0, -0.7f, 0});
  const TrackLabels before = {{9, Role::Head}, {1, Role::LeftHand}};
  EXPECT_EQ(roleOf(hands({head, track(1, {0.17f, 0.87f, 0}, 30, 1.2f)}, before), 1), Role::None);
  EXPECT_EQ(roleOf(hands({head, track(1, {0.17f, 0.35f, 0}, 30, 1.2f)}, before), 1), Role::LeftHand);
}

// Crossed forearms on the chest leave the hands no extremum, and the tracker
// moved the hand ids to the shoulders' bumps (synthetic:cross_arms at 1.90 m:
// both hands 40 cm off through the hold). A track at a fitted shoulder is no
// hand: not labelled, and a label on it is dropped; a hand a forearm from the
// shoulder, or any hand without fitted shoulders, is one.
TEST(HandLabels, AShouldersBumpIsNoHand) {
  const TrackClassifier c = classifier();
  const Track head = track(9, {0, -0.7f, 0});
  const Track bump = track(1, {0.2f, -0.45f, 0.05f}, 30, 0.7f);  // the left shoulder's
  ClassifierCues cues;
  cues.has_shoulders = true;
  cues.shoulders = {(kTorso + Eigen::Vector3f(0.18f, -0.42f, 0.1f)).cast<double>(),
                    (kTorso + Eigen::Vector3f(-0.18f, -0.42f, 0.1f)).cast<double>()};
  const Classified fresh = classify(c, "upper", {head, bump}, torsoOnly(), {{9, Role::Head}}, cues);
  EXPECT_EQ(roleOf(fresh.labels, 1), Role::None);
  EXPECT_EQ(fresh.check(1, Role::LeftHand).reason, R::AtShoulder);
  EXPECT_NEAR(fresh.check(1, Role::LeftHand).limit, 0.13, 1e-6);
  const TrackLabels held = {{9, Role::Head}, {1, Role::LeftHand}};
  EXPECT_EQ(roleOf(classify(c, "upper", {head, bump}, torsoOnly(), held, cues).labels, 1), Role::None);
  EXPECT_EQ(roleOf(classify(c, "upper", {head, bump}, torsoOnly(), held).labels, 1), Role::LeftHand);
  const Track raised = track(1, {0.3f, -0.2f, -0.1f}, 30, 0.9f);  // a hand beside the chest, 0.32 m off
  EXPECT_EQ(roleOf(classify(c, "upper", {head, raised}, torsoOnly(), {{9, Role::Head}}, cues).labels, 1),
            Role::LeftHand);
}

// A foot label given walking in side-on can sit on the other foot once the
// person faces the camera (synthetic:still, full body: the left foot's label
// on the right foot, the right foot unlabelled, the pelvis 12 cm sideways).
// It gives way to a free foot clearly on its side; feet close together, or
// no free foot waiting, keep their labels; without a head to tell the sides
// by, nothing changes.
TEST(FootLabels, AFootLabelAcrossTheBodyGivesWayToTheFootOnItsSide) {
  const Track head = track(9, {0, -0.7f, 0}), right_foot = track(1, {-0.13f, 0.9f, 0}, 30, 1.0f);
  const Track left_foot = track(2, {0.13f, 0.9f, 0}, 30, 1.0f);
  const auto feet = [](const std::vector<Track>& tracks, TrackLabels labels) {
    return classify(classifier(), "full", tracks, torsoOnly(), std::move(labels)).labels;
  };
  const TrackLabels before = {{9, Role::Head}, {1, Role::LeftFoot}};
  const TrackLabels after = feet({head, right_foot, left_foot}, before);
  EXPECT_EQ(roleOf(after, 2), Role::LeftFoot);
  EXPECT_EQ(roleOf(after, 1), Role::RightFoot);

  EXPECT_EQ(roleOf(feet({head, right_foot}, before), 1), Role::LeftFoot);  // no free foot waits
  const Track near_midline = track(1, {-0.03f, 0.9f, 0}, 30, 1.0f);
  EXPECT_EQ(roleOf(feet({head, near_midline, left_foot}, before), 1), Role::LeftFoot);
  const TrackLabels no_head = {{1, Role::LeftFoot}};
  EXPECT_EQ(roleOf(feet({right_foot, left_foot}, no_head), 1), Role::LeftFoot);
}

// Both foot labels across the body: classify frees neither (no free foot
// waits), feetAcross says so for the fitter to exchange them. Not when both
// or one is on its side, near the midline, or extrapolated, nor with a head
// role but no head; the lower body (no head role) tells the sides by the
// facing alone, and turned round the same tracks are on their sides.
TEST(FootLabels, BothFeetAcrossTheBodyAreReportedForTheFitter) {
  const Track head = track(9, {0, -0.7f, 0}), right_foot = track(1, {-0.13f, 0.9f, 0}, 30, 1.0f);
  const Track left_foot = track(2, {0.13f, 0.9f, 0}, 30, 1.0f);
  const TrackClassifier c = classifier();
  const auto across = [&](std::string_view model, const std::vector<Track>& tracks, const TrackLabels& labels,
                          const Eigen::Vector3d& facing = kFacingCamera) {
    return c.feetAcross(skeletonModel(model).roles(), torsoOnly(), tracks, 1.0, facing, labels);
  };
  const TrackLabels swapped = {{9, Role::Head}, {1, Role::LeftFoot}, {2, Role::RightFoot}};
  EXPECT_TRUE(across("full", {head, right_foot, left_foot}, swapped));
  EXPECT_EQ(classify(c, "full", {head, right_foot, left_foot}, torsoOnly(), swapped).labels, swapped);
  EXPECT_FALSE(across("full", {head, right_foot, left_foot},
                      {{9, Role::Head}, {1, Role::RightFoot}, {2, Role::LeftFoot}}));
  const Track near_midline = track(1, {-0.03f, 0.9f, 0}, 30, 1.0f);
  EXPECT_FALSE(across("full", {head, near_midline, left_foot}, swapped));
  const Track other_right = track(2, {-0.2f, 0.9f, 0}, 30, 1.0f);  // both on the right: one on its side
  EXPECT_FALSE(across("full", {head, right_foot, other_right}, swapped));
  Track lost = right_foot;
  lost.state = TrackState::Extrapolated;
  EXPECT_FALSE(across("full", {head, lost, left_foot}, swapped));
  const TrackLabels feet_only = {{1, Role::LeftFoot}, {2, Role::RightFoot}};
  EXPECT_FALSE(across("full", {right_foot, left_foot}, feet_only));  // the sides wait for the head
  EXPECT_TRUE(across("lower", {right_foot, left_foot}, feet_only));
  EXPECT_FALSE(across("lower", {right_foot, left_foot}, feet_only, Eigen::Vector3d(0, 0, 1)));

  TrackLabels labels = swapped;
  swapFootLabels(labels);
  EXPECT_EQ(labels, (TrackLabels{{9, Role::Head}, {1, Role::RightFoot}, {2, Role::LeftFoot}}));
  std::vector<TrackVerdict> verdicts = classify(c, "full", {head, right_foot, left_foot}, torsoOnly(), swapped).verdicts;
  const RoleCheck kept_left = verdicts[1].check(Role::LeftFoot);
  swapFootVerdicts(verdicts);
  EXPECT_EQ(verdicts[1].role, Role::RightFoot);
  EXPECT_EQ(verdicts[1].check(Role::RightFoot).reason, kept_left.reason);
  EXPECT_EQ(verdicts[0].role, Role::Head);
}

// The head's track can change id (a new track while the old one is lost);
// if the new one is too young then, the label goes to a shoulder's bump and
// stayed there while it lived (synthetic:still at 1.70 m: head 23 cm off).
// It gives way to a free track old enough and clearly higher; a track only a
// little higher, or too young, does not take it.
TEST(HeadLabel, AHeadLabelOnAShoulderGivesWayToAClearlyHigherTrack) {
  const Track shoulder = track(1, {0.18f, -0.45f, 0}, 40);
  const TrackLabels before = {{1, Role::Head}};
  const auto head = [&](const Track& other) {
    return classify(classifier(), "upper", {shoulder, other}, torsoOnly(), before).labels;
  };
  EXPECT_EQ(roleOf(head(track(2, {0.0f, -0.7f, 0.02f}, 20)), 2), Role::Head);
  EXPECT_EQ(head(track(2, {0.1f, -0.52f, 0.02f}, 20)), before);
  EXPECT_EQ(head(track(2, {0.0f, -0.7f, 0.02f}, 3)), before);
}

// By geometry the head is the track nearest the torso in XZ among those well
// above it: a bump just above the torso (a shoulder, an elbow) that is nearer
// in XZ does not take the head (with search_radius 0.35 such a track lived
// long enough and did, and the whole fit went 55 cm off on synthetic:still).
TEST(HeadLabel, ABumpJustAboveTheTorsoIsNotTheHead) {
  const std::vector<Track> tracks = {track(1, {0.0f, -0.05f, 0.0f}), track(2, {0.08f, -0.7f, 0.05f})};
  const Classified run = classify(classifier(), "upper", tracks);
  EXPECT_EQ(roleOf(run.labels, 2), Role::Head);
  const RoleCheck& bump = run.check(1, Role::Head);
  EXPECT_EQ(bump.reason, R::NotAboveTorso);
  EXPECT_NEAR(bump.value, 0.05, 1e-6);
  EXPECT_NEAR(bump.limit, 0.3, 1e-6);
}

// Walking in, the head shows about ten frames before it has lived the head's
// lifetime. While no skeleton is fitted, a head track kYoungHeadAge frames old
// may start one; the hands wait for a head that has lived the lifetime.
TEST(HeadLabel, AYoungHeadStartsTheSkeletonAndTheHandsWaitForItsLifetime) {
  const Track hand = track(2, {-0.6f, -0.1f, 0}, 20, 0.7f);
  const auto run = [&](int head_age, bool waiting) {
    return classify(classifier(), "upper", {track(1, {0.0f, -0.6f, 0.05f}, head_age), hand}, torsoOnly(), {},
                    {.waiting = waiting});
  };
  EXPECT_EQ(run(TrackClassifier::kYoungHeadAge, false).check(1, Role::Head).reason, R::TooYoung);
  EXPECT_EQ(run(TrackClassifier::kYoungHeadAge - 1, true).check(1, Role::Head).reason, R::TooYoung);
  const Classified young = run(TrackClassifier::kYoungHeadAge, true);
  EXPECT_EQ(young.labels, (TrackLabels{{1, Role::Head}}));
  EXPECT_EQ(young.check(2, Role::RightHand).reason, R::WaitsForHead);
  EXPECT_EQ(young.check(2, Role::RightHand).value, TrackClassifier::kYoungHeadAge);
  EXPECT_EQ(young.check(2, Role::RightHand).limit, 10);
  const Classified old = run(10, true);  // head.min_lifetime
  EXPECT_EQ(roleOf(old.labels, 2), Role::RightHand);
}

// A head label younger than the lifetime is chosen again each frame, the
// highest young candidate: walking in at 1.90 m the tracker moved the young
// head's id to the shoulder, the label went with it and the head's own new
// track became a hand (synthetic:still, 95 cm off). At the lifetime it stays.
TEST(HeadLabel, AYoungHeadLabelIsChosenAgainEachFrame) {
  const auto head = [&](int shoulder_age) {
    const std::vector<Track> tracks = {track(1, {0.1f, -0.42f, 0.05f}, shoulder_age),
                                       track(2, {0.0f, -0.5f, 0.02f}, TrackClassifier::kYoungHeadAge)};
    return classify(classifier(), "upper", tracks, torsoOnly(), {{1, Role::Head}}).labels;
  };
  EXPECT_EQ(roleOf(head(6), 2), Role::Head);
  EXPECT_EQ(roleOf(head(10), 1), Role::Head);
}

// Side-on, the torso point (the surface under the mask's centroid) lies on
// the near arm, 0.2-0.25 m in front of the head: the head's XZ distance takes
// its depth from the mean of the body's points instead.
TEST(HeadLabel, TheHeadsDepthIsMeasuredFromTheBodysMean) {
  const std::vector<Track> tracks = {track(1, {0.05f, -0.6f, 0.3f})};
  const Classified torso_point = classify(classifier(), "upper", tracks);
  EXPECT_EQ(torso_point.check(1, Role::Head).reason, R::TooFarXZ);
  const Classified body_mean =
      classify(classifier(), "upper", tracks, torsoOnly(), {}, {.body_depth = kTorso.z() + 0.26f});
  EXPECT_EQ(roleOf(body_mean.labels, 1), Role::Head);
  EXPECT_NEAR(body_mean.check(1, Role::Head).value, std::hypot(0.05, 0.04), 1e-5);
}

// A protrusion's tip (features.protrusions) is a hand on the chest, but
// also a shoulder seen side-on, above the torso and nearer it in XZ than the
// head: it is never the head, and a hand only where no extremum qualifies.
TEST(ProtrusionTips, NeverTheHeadAndAHandOnlyWhereNoExtremumQualifies) {
  FeatureSet features = torsoOnly();
  features.points.resize(3);
  features.points[0].source = FeatureSource::Protrusion;
  features.points[1].source = FeatureSource::Protrusion;
  Track bump = track(1, {0.05f, -0.35f, -0.1f}, 20, 0.4f);  // nearer the torso in XZ than the head
  bump.feature = 0;
  Track chest_hand = track(2, {-0.1f, -0.1f, -0.2f}, 20, 0.5f);  // the right hand on the chest
  chest_hand.feature = 1;
  Track head = track(3, {0.1f, -0.7f, 0.1f}, 20, 0.9f);
  head.feature = 2;
  const Classified run = classify(classifier(), "upper", {bump, chest_hand, head}, features);
  EXPECT_EQ(roleOf(run.labels, 3), Role::Head);
  EXPECT_EQ(run.check(1, Role::Head).reason, R::Protrusion);
  EXPECT_EQ(roleOf(run.labels, 2), Role::RightHand);  // no extremum on its side

  // An extremum that qualifies for the right hand wins over the tip, though
  // the tip lies farther along the body.
  Track free_hand = track(4, {-0.5f, 0.0f, 0}, 20, 0.45f);
  const Classified with = classify(classifier(), "upper", {bump, chest_hand, head, free_hand}, features);
  EXPECT_EQ(roleOf(with.labels, 4), Role::RightHand);
  EXPECT_EQ(with.check(2, Role::RightHand).reason, R::Protrusion);
}

// Turned side-on, the near shoulder and upper arm stand out in front of the
// chest: a protrusion's tip is a hand candidate only while the body faces
// the camera (within SkeletonFitter::kCrossingYaw, 45 degrees, the cue the
// fitter gives).
TEST(ProtrusionTips, AHandOnlyFacingTheCamera) {
  FeatureSet features = torsoOnly();
  features.points.resize(2);
  features.points[0].source = FeatureSource::Protrusion;
  Track chest_hand = track(2, {-0.1f, -0.1f, -0.2f}, 20, 0.5f);  // on the person's right turned either way
  chest_hand.feature = 0;
  Track head = track(3, {0.1f, -0.7f, 0.1f}, 20, 0.9f);
  head.feature = 1;
  const auto turned = [](double degrees) {
    const double yaw = degrees * std::numbers::pi / 180;
    return Eigen::Vector3d(-std::sin(yaw), 0, -std::cos(yaw));
  };
  for (const double yaw : {-30.0, -60.0}) {
    SCOPED_TRACE(yaw);
    const ClassifierCues cues{.facing_camera = std::abs(yaw) < SkeletonFitter::kCrossingYaw};
    const Classified run = classify(classifier(), "upper", {chest_hand, head}, features, {}, cues, turned(yaw));
    EXPECT_EQ(roleOf(run.labels, 3), Role::Head);
    if (yaw > -45) {
      EXPECT_EQ(roleOf(run.labels, 2), Role::RightHand);
    } else {
      EXPECT_FALSE(hasRole(run.labels, Role::RightHand));
      EXPECT_EQ(run.check(2, Role::RightHand).reason, R::Protrusion);
    }
  }
}

// Crossed hands (hand_crossing.h) belong across the body: the side checks
// turn round for hands, not for feet.
TEST(ProtrusionTips, CrossedHandsAreLabelledAcrossTheBody) {
  const TrackClassifier c = classifier();
  const std::vector<FeatureRole> roles = skeletonModel("upper").roles();
  const std::vector<Track> tracks = {track(1, {0, -0.6f, 0.02f}), track(2, {-0.4f, -0.1f, 0}, 20, 0.6f)};
  TrackLabels labels;
  c.classify(roles, torsoOnly(), tracks, 1.0, kFacingCamera, labels, nullptr, {.hands_crossed = true});
  EXPECT_EQ(roleOf(labels, 2), Role::LeftHand);  // on the person's right
  labels.clear();
  c.classify(roles, torsoOnly(), tracks, 1.0, kFacingCamera, labels);
  EXPECT_EQ(roleOf(labels, 2), Role::RightHand);
}

}  // namespace
}  // namespace opensf
