// The Fitting module: skeleton models, kinematics, minimisers, classification
// and the fitted skeleton on synthetic and real frames.
#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <set>
#include <string_view>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/eval/joint_scoring.h"
#include "core/fitting/pose_problem.h"
#include "core/fitting/skeleton_fitter.h"
#include "core/fitting/skeleton_model.h"
#include "core/io/depth_png.h"
#include "core/params/param_table.h"
#include "core/pipeline/pipeline.h"
#include "core/sources/source_factory.h"
#include "core/synthetic/motion_clip.h"
#include "core/synthetic/synthetic_source.h"
#include "core/util/error.h"
#include "test_support.h"

namespace opensf {
namespace {

std::vector<std::string> jointNames(const SkeletonModel& m) {
  std::vector<std::string> names;
  for (const auto& j : m.joints)
    if (!j.hidden) names.emplace_back(j.name);
  return names;
}

TEST(SkeletonModels, EachModelHasTheManualsJoints) {
  using V = std::vector<std::string>;
  EXPECT_EQ(jointNames(skeletonModel("upper")),
            (V{"torso", "neck", "head", "left_shoulder", "left_elbow", "left_hand", "right_shoulder", "right_elbow",
               "right_hand"}));
  EXPECT_EQ(jointNames(skeletonModel("lower")),
            (V{"torso", "pelvis", "left_hip", "left_knee", "left_foot", "right_hip", "right_knee", "right_foot"}));
  EXPECT_EQ(jointNames(skeletonModel("full")).size(), 16u);
  EXPECT_EQ(jointNames(skeletonModel("simple")), (V{"torso", "neck", "head", "left_hand", "right_hand"}));
  EXPECT_EQ(jointNames(skeletonModel("manipulator")), (V{"base", "elbow", "end"}));
  EXPECT_FALSE(skeletonModel("manipulator").optimise_size);
  EXPECT_TRUE(skeletonModel("full").optimise_size);
  EXPECT_THROW(skeletonModel("octopus"), Error);
}

// Side-on, a far shoulder or hip lies behind the near one: held by its
// surface only from the front. The lower body alone keeps its hips held both
// ways, with nothing else to hold its yaw and depth (docs/fitting.md, Energy).
TEST(SkeletonModels, OnlyAnUpperBodysHipsAreHeldOnlyFromTheFront) {
  for (const char* model : {"upper", "lower", "full"}) {
    SCOPED_TRACE(model);
    const SkeletonModel& m = skeletonModel(model);
    const bool upper = m.find("neck") >= 0;
    for (const auto& j : m.joints) {
      const std::string_view name = j.name;
      if (name.ends_with("_shoulder")) {
        EXPECT_TRUE(j.may_be_hidden) << name;
      } else if (name.ends_with("_hip")) {
        EXPECT_EQ(j.may_be_hidden, upper) << name;
      } else if (name == "torso" || name == "pelvis" || name.ends_with("_knee")) {
        EXPECT_FALSE(j.may_be_hidden) << name;
      }
    }
  }
}

TEST(SkeletonModels, ClassifierDefaultsAreTheManuals) {
  const ClassifierParams c;
  EXPECT_EQ(c.head_max_xz_distance, 0.1);
  EXPECT_EQ(c.head_min_lifetime, 10);
  EXPECT_EQ(c.head_max_mean_speed, 0.2);
  EXPECT_EQ(c.hand_torso_height_tolerance, 0.3);
  EXPECT_EQ(c.hand_min_lifetime, 5);
  EXPECT_EQ(c.hand_min_summed_rel_mean_speed, 0.05);
  EXPECT_EQ(c.foot_torso_height_tolerance, 0.3);
  EXPECT_EQ(c.foot_min_lifetime, 10);
  EXPECT_EQ(c.manipulator_torso_height_tolerance, 0.2);
  EXPECT_EQ(c.manipulator_min_lifetime, 10);
  EXPECT_EQ(c.manipulator_min_summed_rel_mean_speed, 0.03);
  EXPECT_EQ(c.manipulator_min_rel_speed, 0.08);
  const FittingParams f;
  EXPECT_EQ(f.ccd_max_iter, 1);
  EXPECT_EQ(f.nn_depth_step, 3);
  EXPECT_EQ(f.nn_geo_cutoff_factor, 0.5);
}

TEST(SkeletonKinematics, RestPoseHasTheBoneLengthsAndFacesTheCamera) {
  const SkeletonModel& m = skeletonModel("upper");
  SkeletonKinematics kin(m);
  PosedJoints posed;
  kin.forward(kin.restPose({0, 0, 2.5}, 1.0), posed);
  const int neck = m.find("neck"), head = m.find("head"), rs = m.find("right_shoulder"), ls = m.find("left_shoulder");
  EXPECT_NEAR((posed.position[head] - posed.position[neck]).norm(), m.joints[head].offset.norm(), 1e-9);
  EXPECT_LT(posed.position[head].y(), posed.position[neck].y());  // up is -y
  EXPECT_LT(posed.position[rs].x(), posed.position[ls].x());      // the person's right is the image's left
  // Size scales every bone.
  PosedJoints big;
  kin.forward(kin.restPose({0, 0, 2.5}, 1.2), big);
  EXPECT_NEAR((big.position[head] - big.position[neck]).norm(), 1.2 * m.joints[head].offset.norm(), 1e-9);
}

TEST(SkeletonKinematics, LimitsClampAndAnglesMoveTheRightWay) {
  const SkeletonModel& m = skeletonModel("upper");
  SkeletonKinematics kin(m);
  PoseVector pose = kin.restPose({0, 0, 2.5});
  const int rs = m.find("right_shoulder"), re = m.find("right_elbow"), rh = m.find("right_hand");
  const int abduct = kin.dofBegin(rs), elbow = kin.dofBegin(re);
  pose[abduct] = 90;  // right arm straight out to the image's left
  pose[elbow] = 0;
  PosedJoints posed;
  kin.forward(pose, posed);
  EXPECT_NEAR(posed.position[re].y(), posed.position[rs].y(), 1e-6);
  EXPECT_LT(posed.position[re].x(), posed.position[rs].x() - 0.3);
  pose[elbow] = 30;  // beyond the hinge (0 .. -160): clamped
  pose[kin.sizeIndex()] = 3;
  kin.clamp(pose);
  EXPECT_EQ(pose[elbow], 0);
  EXPECT_EQ(pose[kin.sizeIndex()], SkeletonKinematics::kMaxSize);
  pose[elbow] = -90;  // the forearm bends toward the camera
  kin.forward(pose, posed);
  EXPECT_LT(posed.position[rh].z(), posed.position[re].z() - 0.25);
}

// Targets at every joint of a known pose: the minimiser must find it again.
PoseProblem problemFor(const SkeletonKinematics& kin, const PoseVector& truth, const PoseVector& start) {
  PoseProblem problem(kin);
  PosedJoints posed;
  kin.forward(truth, posed);
  problem.targets.resize(kin.model().joints.size());
  for (std::size_t j = 0; j < posed.position.size(); ++j) problem.targets[j] = {true, false, posed.position[j], 1.0};
  problem.previous = start;
  problem.angle_pull = 1e-6;
  problem.size_pull = 1e-6;
  problem.size_prior = 0;
  return problem;
}

PoseVector targetPose(const SkeletonKinematics& kin) {
  const SkeletonModel& m = kin.model();
  PoseVector truth = kin.restPose({0.1, -0.05, 2.4}, 1.05);
  truth[kin.dofBegin(m.find("left_shoulder"))] = -60;  // left arm half raised
  truth[kin.dofBegin(m.find("left_elbow"))] = -40;
  truth[kin.dofBegin(m.find("right_shoulder")) + 1] = -45;  // right arm forward
  truth[kin.dofBegin(m.find("right_elbow"))] = -30;
  truth[3] = 10;  // a little yaw
  return truth;
}

double worstJointError(const SkeletonKinematics& kin, const PoseVector& a, const PoseVector& b) {
  PosedJoints pa, pb;
  kin.forward(a, pa);
  kin.forward(b, pb);
  double worst = 0;
  for (std::size_t j = 0; j < pa.position.size(); ++j) worst = std::max(worst, (pa.position[j] - pb.position[j]).norm());
  return worst;
}

// A target free behind holds its joint only from the front: behind the
// point along the camera ray costs nothing, in front or beside it does.
TEST(PoseMinimisers, ATargetFreeBehindHoldsOnlyFromTheFront) {
  JointTarget t{.active = true, .point = {0, 0, 2}, .weight = 1, .free_behind = true};
  EXPECT_NEAR(t.offset({0, 0, 2.3}).norm(), 0.0, 1e-12);
  EXPECT_TRUE(t.offset({0, 0, 1.8}).isApprox(Eigen::Vector3d(0, 0, -0.2)));
  EXPECT_TRUE(t.offset({0.1, 0, 2.3}).isApprox(Eigen::Vector3d(0.1, 0, 0)));
  t.free_behind = false;
  EXPECT_TRUE(t.offset({0, 0, 2.3}).isApprox(Eigen::Vector3d(0, 0, 0.3)));
  // Off the axis: free along the camera ray, not along z.
  JointTarget side{.active = true, .point = {1.5, 0, 2}, .weight = 1, .free_behind = true};
  EXPECT_NEAR(side.offset({1.5 * 1.2, 0, 2 * 1.2}).norm(), 0.0, 1e-12);
  EXPECT_NEAR(side.offset({1.5, 0, 2.5}).norm(), 0.3, 1e-12);  // 0.5 deeper: 0.4 along the ray, 0.3 across
}

TEST(PoseMinimisers, CcdConvergesOnAKnownPose) {
  SkeletonKinematics kin(skeletonModel("upper"));
  const PoseVector truth = targetPose(kin);
  PoseVector pose = kin.restPose({0.0, 0.0, 2.5}, 1.0);
  const PoseProblem problem = problemFor(kin, truth, pose);
  const double start = problem.energy(pose);
  for (int sweep = 0; sweep < 60; ++sweep) minimiseCcd(problem, pose);
  EXPECT_LT(problem.energy(pose), 1e-3 * start);
  EXPECT_LT(worstJointError(kin, pose, truth), 0.03);
}

TEST(PoseMinimisers, LevenbergMarquardtAgreesWithCcdOnAnEasyPose) {
  SkeletonKinematics kin(skeletonModel("upper"));
  const PoseVector truth = targetPose(kin);
  PoseVector ccd = kin.restPose({0.05, -0.02, 2.45}, 1.0);
  PoseVector lm = ccd;
  const PoseProblem problem = problemFor(kin, truth, ccd);
  for (int sweep = 0; sweep < 60; ++sweep) minimiseCcd(problem, ccd);
  minimiseLm(problem, lm, 4000);
  EXPECT_LT(worstJointError(kin, lm, truth), 0.03);
  EXPECT_LT(worstJointError(kin, lm, ccd), 0.04);
}

// No target active: only the priors (pulls, heading, size prior) act.
PoseProblem priorsOnly(const SkeletonKinematics& kin, const PoseVector& start) {
  PoseProblem problem(kin);
  problem.targets.resize(kin.model().joints.size());
  problem.previous = start;
  return problem;
}

// The heading term alone turns the root's yaw to the heading, in both
// minimisers (LM here with fewer residuals than unknowns), and costs nothing
// when it is off.
TEST(PoseMinimisers, HeadingDrawsTheYaw) {
  SkeletonKinematics kin(skeletonModel("upper"));
  const PoseVector start = kin.restPose({0.0, 0.0, 2.5}, 1.0);
  PoseProblem problem = priorsOnly(kin, start);
  problem.heading_dof = 3;  // the root's yaw
  ASSERT_EQ(kin.dof(3).kind, DofKind::RotateY);
  problem.heading_weight = 0;
  EXPECT_DOUBLE_EQ(problem.energy(start), 0);
  for (const double heading : {-70.0, 40.0}) {
    problem.heading = heading;
    problem.heading_weight = 0.05;
    PoseVector ccd = start, lm = start;
    for (int sweep = 0; sweep < 30; ++sweep) minimiseCcd(problem, ccd);
    minimiseLm(problem, lm, 2000);
    // Where the heading and the pull toward the previous yaw (0) balance.
    const double balance = heading * problem.heading_weight / (problem.heading_weight + problem.angle_pull);
    EXPECT_NEAR(ccd[3], balance, 1.0);
    EXPECT_NEAR(lm[3], balance, 1.0);
    Eigen::VectorXd residuals;
    problem.residuals(ccd, residuals);
    EXPECT_NEAR(residuals.squaredNorm(), problem.energy(ccd), 1e-12);
  }
}

// With the yaw's window turned round (heading_centre 180) both minimisers
// take the yaw past the model's +-90 toward a heading behind the camera's
// view, and no farther than the window's limit.
TEST(PoseMinimisers, TheYawsWindowTurnsRound) {
  SkeletonKinematics kin(skeletonModel("upper"));
  PoseVector start = kin.restPose({0.0, 0.0, 2.5}, 1.0);
  start[3] = 120;
  PoseProblem problem = priorsOnly(kin, start);
  problem.heading_dof = 3;
  problem.heading_centre = 180;
  problem.heading_weight = 0.05;
  for (const double heading : {200.0, 300.0}) {
    problem.heading = heading;
    PoseVector ccd = start, lm = start;
    for (int sweep = 0; sweep < 30; ++sweep) minimiseCcd(problem, ccd);
    minimiseLm(problem, lm, 2000);
    const double balance = (heading * problem.heading_weight + 120 * problem.angle_pull) /
                           (problem.heading_weight + problem.angle_pull);
    const double expected = std::min(balance, 270.0);
    EXPECT_NEAR(ccd[3], expected, 1.0);
    EXPECT_NEAR(lm[3], expected, 1.0);
  }
}

// With no target, the size settles where the pull toward last frame's size
// and the prior toward the reference body (1) balance, in both minimisers.
TEST(PoseMinimisers, SizePriorDrawsTheSizeTowardTheReference) {
  SkeletonKinematics kin(skeletonModel("lower"));
  const PoseVector start = kin.restPose({0.0, 0.0, 2.5}, 0.8);
  PoseProblem problem = priorsOnly(kin, start);
  problem.size_pull = 0.5;
  problem.size_prior = 0.3;
  PoseVector ccd = start, lm = start;
  for (int sweep = 0; sweep < 30; ++sweep) minimiseCcd(problem, ccd);
  minimiseLm(problem, lm, 2000);
  const double balance = (0.5 * 0.8 + 0.3 * 1.0) / (0.5 + 0.3);
  EXPECT_NEAR(ccd[kin.sizeIndex()], balance, 0.01);
  EXPECT_NEAR(lm[kin.sizeIndex()], balance, 0.01);
  Eigen::VectorXd residuals;
  problem.residuals(ccd, residuals);
  EXPECT_NEAR(residuals.squaredNorm(), problem.energy(ccd), 1e-12);
}

// Levenberg-Marquardt reads a free-behind target as the energy does (its
// residuals are the target's offset): a joint behind the point along the
// camera ray costs nothing and is left there, one in front is pulled back to
// the point, one behind but beside the ray is pulled onto the ray, not in
// front of the point (LM's scaled steps may slide it along the ray, where it
// is free). The torso (the root, placed by its free translation) carries the
// one target.
TEST(PoseMinimisers, LevenbergMarquardtHoldsAFreeBehindTargetOnlyFromTheFront) {
  SkeletonKinematics kin(skeletonModel("upper"));
  const int torso = kin.model().find("torso");
  const Eigen::Vector3d point(0.3, -0.2, 2.2);  // off the optical axis: the ray is not z
  const Eigen::Vector3d ray = point.normalized();
  const Eigen::Vector3d across = ray.cross(Eigen::Vector3d::UnitY()).normalized();
  const double behind = 1.15, in_front = 0.85;  // of the point's distance from the camera
  struct Fit {
    double start_residual;  // the residual vector's norm at the start
    Eigen::Vector3d torso;  // after LM
  };
  const auto fitFrom = [&](const Eigen::Vector3d& start, bool free_behind) {
    PoseVector pose = kin.restPose(start);        // the torso stands at the root's translation
    PoseProblem problem = priorsOnly(kin, pose);  // every prior is 0 at the start
    problem.targets[torso] = {.active = true, .point = point, .weight = 1, .free_behind = free_behind};
    Eigen::VectorXd residuals;
    problem.residuals(pose, residuals);
    minimiseLm(problem, pose, 2000);
    PosedJoints posed;
    kin.forward(pose, posed);
    return Fit{residuals.norm(), posed.position[torso]};
  };

  const Fit from_behind = fitFrom(behind * point, true);
  EXPECT_NEAR(from_behind.start_residual, 0.0, 1e-12);
  EXPECT_NEAR((from_behind.torso - behind * point).norm(), 0.0, 1e-9);  // not pulled forward
  // The same start held by an ordinary target is pulled to the point: it is
  // the free-behind that leaves the joint where it is.
  const Fit held = fitFrom(behind * point, false);
  EXPECT_NEAR(held.start_residual, (behind - 1) * point.norm(), 1e-9);
  EXPECT_NEAR((held.torso - point).norm(), 0.0, 1e-3);

  const Fit from_front = fitFrom(in_front * point, true);
  EXPECT_NEAR(from_front.start_residual, (1 - in_front) * point.norm(), 1e-9);
  EXPECT_NEAR((from_front.torso - point).norm(), 0.0, 1e-3);  // pulled back to the point

  const Fit from_beside = fitFrom(behind * point + 0.1 * across, true);
  EXPECT_NEAR(from_beside.start_residual, 0.1, 1e-9);  // only the sideways part costs
  EXPECT_NEAR((from_beside.torso - from_beside.torso.dot(ray) * ray).norm(), 0.0, 1e-3);  // onto the ray
  EXPECT_GE(from_beside.torso.dot(ray), point.norm() - 1e-3);                              // still behind the point
}

// A synthetic person who stands still from frame 1 (no walk in).
std::unique_ptr<SyntheticSource> stillPerson(const std::string& pose_json) {
  MotionClip clip = parseMotionClip(R"({"name": "test_still", "fps": 30, "keys": [{"dt": 0.0, "pose": )" + pose_json +
                                        R"(}, {"dt": 1.5, "pose": {}}]})",
                                    "test");
  return std::make_unique<SyntheticSource>(std::move(clip), SyntheticParams{}, "synthetic:test_still");
}

TEST(SkeletonFitting, StillPersonGetsHeadAndBothHandsWithin15Frames) {
  const auto source = stillPerson(R"({"x": 0.0, "z": 2.6, "right_shoulder_abduct": 60, "left_shoulder_abduct": 60})");
  Pipeline pipeline(ParamSet{}, source->info().intrinsics);
  Frame frame;
  FrameResult r;
  int frames = 0;
  for (; frames <= 16 && source->read(frame); ++frames) pipeline.process(frame, r);
  ASSERT_TRUE(r.skeleton.fitted);
  for (const char* name : {"head", "left_hand", "right_hand"}) {
    SCOPED_TRACE(name);
    const SkeletonJoint* j = r.skeleton.find(name);
    ASSERT_NE(j, nullptr);
    EXPECT_EQ(j->state, JointState::Tracked);
    const JointTruth* gt = nullptr;
    for (const auto& t : r.truth->joints)
      if (t.name == name) gt = &t;
    ASSERT_NE(gt, nullptr);
    EXPECT_LT((j->position - gt->position).norm(), 0.10f);
  }
  // The person's right hand is on the image's left.
  EXPECT_LT(r.skeleton.find("right_hand")->pixel.x, r.skeleton.find("left_hand")->pixel.x);
}

TEST(SkeletonFitting, EveryModelFitsAndReportsAllItsJoints) {
  for (const char* model : {"upper", "lower", "full", "simple", "manipulator"}) {
    SCOPED_TRACE(model);
    const auto source = stillPerson(R"({"x": 0.0, "z": 2.6, "right_shoulder_abduct": 60, "left_shoulder_abduct": 60})");
    ParamSet params;
    params.fitting.skeleton = model;
    for (const char* minimiser : {"ccd", "lm"}) {
      params.fitting.minimizer = minimiser;
      Pipeline pipeline(params, source->info().intrinsics);
      source->seek(0);
      Frame frame;
      FrameResult r;
      for (int i = 0; i <= 20 && source->read(frame); ++i) pipeline.process(frame, r);
      ASSERT_TRUE(r.skeleton.fitted);
      EXPECT_EQ(r.skeleton.joints.size(), jointNames(skeletonModel(model)).size());
      for (const auto& j : r.skeleton.joints) {
        EXPECT_TRUE(j.position.allFinite()) << j.name;
        EXPECT_GE(j.confidence, 0.f);
        EXPECT_LE(j.confidence, 1.f);
      }
    }
  }
}

TEST(SkeletonFitting, AStateFromAnotherModelStartsAFreshFit) {
  const auto source = stillPerson(R"({"x": 0.0, "z": 2.6})");
  Pipeline pipeline(ParamSet{}, source->info().intrinsics);
  Frame frame;
  FrameResult r;
  for (int i = 0; i <= 12 && source->read(frame); ++i) pipeline.process(frame, r);
  const PipelineState upper = pipeline.saveState();
  ParamSet full;
  full.fitting.skeleton = "full";
  pipeline.setParams(full);
  pipeline.restoreState(upper);  // as the workbench does when re-processing a frame
  pipeline.process(frame, r);
  ASSERT_TRUE(r.skeleton.fitted);
  EXPECT_EQ(r.skeleton.model, "full");
  EXPECT_EQ(r.skeleton.joints.size(), 16u);
}

TEST(SkeletonFitting, UnknownModelOrMinimiserIsNamed) {
  ParamSet params;
  params.fitting.minimizer = "newton";
  try {
    Pipeline pipeline(params, CameraIntrinsics::kinectV1());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fitting.minimizer"), std::string::npos);
  }
}

TEST(SkeletonFitting, HandsInFrontOfTheTorsoAreExtrapolated) {
  // Arms out for a second (classified), then both hands in front of the belly:
  // the geodesic map no longer ends at them.
  MotionClip clip = parseMotionClip(
      R"({"name": "test_front", "fps": 30, "keys": [
        {"dt": 0.0, "pose": {"x": 0.0, "z": 2.6, "right_shoulder_abduct": 60, "left_shoulder_abduct": 60}},
        {"dt": 1.0, "pose": {}},
        {"dt": 0.8, "pose": {"right_shoulder_abduct": 10, "left_shoulder_abduct": 10, "right_shoulder_flex": 40,
                              "left_shoulder_flex": 40, "right_elbow": 90, "left_elbow": 90}},
        {"dt": 1.0, "pose": {}}]})",
      "test");
  SyntheticSource source(std::move(clip), SyntheticParams{}, "synthetic:test_front");
  Pipeline pipeline(ParamSet{}, source.info().intrinsics);
  Frame frame;
  FrameResult r;
  while (source.read(frame)) pipeline.process(frame, r);
  ASSERT_TRUE(r.skeleton.fitted);
  for (const char* name : {"left_hand", "right_hand"}) {
    SCOPED_TRACE(name);
    const SkeletonJoint* j = r.skeleton.find(name);
    EXPECT_NE(j->state, JointState::NotTracked);
    for (const auto& t : r.truth->joints)
      if (t.name == name) {
        EXPECT_LT((j->position - t.position).norm(), 0.20f);
      }
  }
}

struct HandBoxes {
  const char* file;
  cv::Rect head, image_left_hand, image_right_hand;  // hand-labelled (see test_features.cpp)
};
const HandBoxes kSkeltrack[] = {
    {"depth-data-1028894671.png", {255, 90, 100, 100}, {60, 320, 90, 90}, {455, 295, 95, 85}},
    {"depth-data-1045879925.png", {280, 90, 100, 110}, {60, 70, 90, 90}, {480, 60, 90, 90}},
    {"depth-data-1058893191.png", {265, 90, 100, 100}, {80, 180, 90, 90}, {430, 160, 90, 90}},
    {"depth-data-1070905432.png", {270, 100, 100, 100}, {0, 20, 80, 80}, {395, 290, 95, 80}},
    {"depth-data-1166565565.png", {270, 40, 110, 110}, {70, 370, 100, 70}, {410, 0, 100, 100}},
};

// The real frames as the issue describes the sequence: an empty frame, then
// the still frame 15 times. The camera is taken as unmirrored, so the
// person's right hand is the one on the image's left.
TEST(SkeletonFitting, RealFramesGetHeadAndHandsOnTheCorrectSide) {
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  for (const HandBoxes& boxes : kSkeltrack) {
    SCOPED_TRACE(boxes.file);
    const cv::Mat1w depth = readDepthPng(dir / boxes.file);
    Pipeline pipeline(ParamSet{}, CameraIntrinsics::kinectV1(depth.cols, depth.rows));
    FrameResult r;
    Frame frame;
    frame.depth = cv::Mat1w(depth.size(), std::uint16_t{0});
    pipeline.process(frame, r);
    for (int i = 1; i <= 15; ++i) {
      frame.depth = depth;
      frame.index = i;
      pipeline.process(frame, r);
    }
    ASSERT_TRUE(r.skeleton.fitted);
    const auto inside = [&](const char* name, const cv::Rect& box) {
      const SkeletonJoint* j = r.skeleton.find(name);
      EXPECT_NE(j->state, JointState::NotTracked) << name;
      EXPECT_TRUE(box.contains(cv::Point(j->pixel))) << name << " at " << j->pixel << ", expected in " << box;
    };
    inside("head", boxes.head);
    inside("right_hand", boxes.image_left_hand);
    inside("left_hand", boxes.image_right_hand);
  }
}

// The stills played one after another in one pipeline, as in one folder (an
// empty frame, then each still 15 times): each switch moves the hands
// farther than the search radius, and a lost hand's label moves on to the
// hand's new track once that is old enough (5 frames) instead of waiting for
// the lost one to expire (10). Checked at the fifth frame after the switches
// to stills 2-4, and at the last still's last frame: its raised left hand
// comes only at its eighth (without kHandReach the right hand's extrapolator
// turned the fit 61 degrees round and the left hand was never labelled).
TEST(SkeletonFitting, RealStillsPlayedInOnePipelineGetTheirHandsSoonAfterEachSwitch) {
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  std::vector<cv::Mat1w> stills;
  for (const HandBoxes& boxes : kSkeltrack) stills.push_back(readDepthPng(dir / boxes.file));
  Pipeline pipeline(ParamSet{}, CameraIntrinsics::kinectV1(stills[0].cols, stills[0].rows));
  FrameResult r;
  Frame frame;
  frame.depth = cv::Mat1w(stills[0].size(), std::uint16_t{0});
  pipeline.process(frame, r);
  for (std::size_t s = 0; s < stills.size(); ++s) {
    for (int i = 1; i <= 15; ++i) {
      frame.depth = stills[s];
      ++frame.index;
      pipeline.process(frame, r);
      const bool last = s + 1 == stills.size();
      if (s == 0 || i != (last ? 15 : 5)) continue;
      SCOPED_TRACE(kSkeltrack[s].file);
      ASSERT_TRUE(r.skeleton.fitted);
      const auto inside = [&](const char* name, const cv::Rect& box) {
        const SkeletonJoint* j = r.skeleton.find(name);
        EXPECT_EQ(j->state, JointState::Tracked) << name;
        EXPECT_TRUE(box.contains(cv::Point(j->pixel))) << name << " at " << j->pixel << ", expected in " << box;
      };
      inside("head", kSkeltrack[s].head);
      inside("right_hand", kSkeltrack[s].image_left_hand);
      inside("left_hand", kSkeltrack[s].image_right_hand);
    }
  }
}

// The 2012 behaviour on still people, kept behind fitting.classify_by_motion:
// the real frame repeated exactly never moves, so its hands are never classified.
TEST(SkeletonFitting, ManualMotionRuleWaitsForMovement) {
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  const cv::Mat1w depth = readDepthPng(dir / kSkeltrack[0].file);
  for (bool by_motion : {true, false}) {
    ParamSet params;
    params.fitting.classify_by_motion = by_motion;
    Pipeline pipeline(params, CameraIntrinsics::kinectV1(depth.cols, depth.rows));
    FrameResult r;
    Frame frame;
    frame.depth = cv::Mat1w(depth.size(), std::uint16_t{0});
    pipeline.process(frame, r);
    frame.depth = depth;
    for (int i = 1; i <= 30; ++i) pipeline.process(frame, r);
    ASSERT_TRUE(r.skeleton.fitted);
    EXPECT_EQ(r.skeleton.labelOf(r.skeleton.find("head")->track_id), "head");
    EXPECT_EQ(r.skeleton.find("left_hand")->track_id >= 0, !by_motion) << "by motion: " << by_motion;
  }
}

TEST(SkeletonFitting, SameInputSameJointsAndStepBackRestoresThem) {
  const auto run = [](int frames, std::vector<SkeletonResult>& out) {
    auto source = openSource("synthetic:wave_right", ParamSet{});
    Pipeline pipeline(ParamSet{}, source->info().intrinsics);
    Frame frame;
    FrameResult r;
    for (int i = 0; i < frames && source->read(frame); ++i) {
      pipeline.process(frame, r);
      out.push_back(r.skeleton);
    }
  };
  std::vector<SkeletonResult> a, b;
  run(90, a);
  run(90, b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < a[i].joints.size(); ++j) ASSERT_EQ(a[i].joints[j].position, b[i].joints[j].position);

  // Save before frame 60, process 60..69, restore, process again: identical.
  auto source = openSource("synthetic:wave_right", ParamSet{});
  Pipeline pipeline(ParamSet{}, source->info().intrinsics);
  Frame frame;
  FrameResult r;
  for (int i = 0; i < 60 && source->read(frame); ++i) pipeline.process(frame, r);
  const PipelineState saved = pipeline.saveState();
  std::vector<Eigen::Vector3f> first, second;
  for (int i = 0; i < 10 && source->read(frame); ++i) {
    pipeline.process(frame, r);
    for (const auto& j : r.skeleton.joints) first.push_back(j.position);
  }
  pipeline.restoreState(saved);
  dynamic_cast<RecordedSource&>(*source).seek(60);
  for (int i = 0; i < 10 && source->read(frame); ++i) {
    pipeline.process(frame, r);
    for (const auto& j : r.skeleton.joints) second.push_back(j.position);
  }
  EXPECT_EQ(first, second);
}

const JointTruth* truthOf(const FrameResult& r, std::string_view name) {
  for (const auto& t : r.truth->joints)
    if (t.name == name) return &t;
  return nullptr;
}

TEST(SkeletonFitting, APersonWhoLeavesAndComesBackIsPickedUpAgain) {
  // Stands with arms out, walks out of view to the left (yaw -90 faces -x),
  // comes back facing the way it walks.
  MotionClip clip = parseMotionClip(
      R"({"name": "test_leave", "fps": 30, "keys": [
        {"dt": 0.0, "pose": {"x": 0.0, "z": 2.6, "right_shoulder_abduct": 60, "left_shoulder_abduct": 60}},
        {"dt": 1.0, "pose": {}},
        {"dt": 0.5, "pose": {"yaw": -90}},
        {"dt": 3.0, "pose": {"x": -3.5}, "gait": "walk"},
        {"dt": 0.5, "pose": {"yaw": 90}},
        {"dt": 3.0, "pose": {"x": 0.0}, "gait": "walk"},
        {"dt": 0.7, "pose": {"yaw": 0}},
        {"dt": 1.5, "pose": {}}]})",
      "test");
  SyntheticSource source(std::move(clip), SyntheticParams{}, "synthetic:test_leave");
  Pipeline pipeline(ParamSet{}, source.info().intrinsics);
  Frame frame;
  FrameResult r;
  bool lost = false;
  while (source.read(frame)) {
    pipeline.process(frame, r);
    lost |= !r.skeleton.fitted && frame.index > 40;
  }
  EXPECT_TRUE(lost) << "the person never left the view";
  ASSERT_TRUE(r.skeleton.fitted);
  for (const char* name : {"head", "left_hand", "right_hand"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(r.skeleton.find(name)->state, JointState::Tracked);
    EXPECT_LT((r.skeleton.find(name)->position - truthOf(r, name)->position).norm(), 0.10f);
  }
}

// A full turn on the spot, arms a little out, by people taller than the
// model's reference (1.75 m). The labels go with the hands while the back is
// to the camera, so facing it again they are the wrong way round, and the fit
// stayed side-on with the hands swapped (each about 90 cm off at the end)
// until the pose facing the camera with the labels exchanged was also tried.
TEST(SkeletonFitting, AfterTurningRoundTheHandsAreOnTheirOwnSides) {
  for (const double height : {1.80, 1.90}) {
    SCOPED_TRACE(height);
    MotionClip clip = parseMotionClip(
        R"({"name": "test_turn_round", "fps": 30, "keys": [
          {"dt": 0.0, "pose": {"x": 0.0, "z": 2.7, "right_shoulder_abduct": 25, "left_shoulder_abduct": 25}},
          {"dt": 1.0, "pose": {}},
          {"dt": 1.2, "pose": {"yaw": 90}},
          {"dt": 1.2, "pose": {"yaw": 180}},
          {"dt": 1.2, "pose": {"yaw": 270}},
          {"dt": 1.2, "pose": {"yaw": 360}},
          {"dt": 1.5, "pose": {}}]})",
        "test");
    SyntheticParams person;
    person.height = height;
    SyntheticSource source(std::move(clip), person, "synthetic:test_turn_round");
    Pipeline pipeline(ParamSet{}, source.info().intrinsics);
    Frame frame;
    FrameResult r;
    while (source.read(frame)) pipeline.process(frame, r);
    ASSERT_TRUE(r.skeleton.fitted);
    for (const char* name : {"head", "left_hand", "right_hand"}) {
      SCOPED_TRACE(name);
      EXPECT_LT((r.skeleton.find(name)->position - truthOf(r, name)->position).norm(), 0.10f);
    }
  }
}

TEST(SkeletonFitting, ASecondPersonBehindDoesNotStealTheSkeleton) {
  ParamSet params;
  params.synthetic.second_person = true;
  int scored = 0, far = 0;
  JointScorer scorer;
  test::runPipeline("synthetic:demo", params, [&](const FrameResult& r) {
    const JointTruth* torso = truthOf(r, "torso");
    if (r.skeleton.fitted && torso && torso->visible && r.index >= 100) {
      ++scored;
      far += (r.skeleton.find("torso")->position - torso->position).norm() > 0.35f;
      scorer.add(r.index, r.skeleton, *r.truth);
    }
    return r.index < 699;
  });
  EXPECT_GT(scored, 400);
  EXPECT_LE(far, scored / 100);
  // Merged into the mask where the two overlap, the person behind once took
  // a hand label through the geodesic map's bridge: the mean error over these
  // frames was 8.9 cm then, 7.0 since no island more than 0.4 m behind the
  // body is bridged.
  EXPECT_LT(100 * scorer.summary().overall.meanError(), 8.0);
}

// Walking in side-on (synthetic:t_pose's entry, right side to the camera,
// walking toward the image's right): the torso turns side-on (the right
// shoulder nearer the camera than the left), and the near hand, told left
// from right across the turned body rather than by the image's torso-head
// line, is the right one. With that 2D line the right hand was 37 cm off
// (median) over these frames. With or without the walking heading.
TEST(SkeletonFitting, WalkingSideOnTheNearHandIsTheRightOne) {
  for (const bool heading : {true, false}) {
    SCOPED_TRACE(heading ? "heading from walk" : "no heading");
    ParamSet params;
    params.fitting.heading_from_walk = heading;
    JointScorer scorer;
    double depth_gap = 0;  // left shoulder's z minus the right's, summed
    int fitted = 0;
    test::runPipeline("synthetic:t_pose", params, [&](const FrameResult& r) {
      if (r.index >= 62 && r.skeleton.fitted) {
        scorer.add(r.index, r.skeleton, *r.truth);
        depth_gap += r.skeleton.find("left_shoulder")->position.z() - r.skeleton.find("right_shoulder")->position.z();
        ++fitted;
      }
      return r.index < 85;
    });
    ASSERT_GE(fitted, 20);
    const EvalSummary e = scorer.summary();
    const auto joint = [&](std::string_view name) {
      for (const auto& j : e.joints)
        if (j.name == name) return j;
      ADD_FAILURE() << name << " not scored";
      return JointScore{};
    };
    const JointScore hand = joint("right_hand");
    EXPECT_LT(hand.medianError(), 0.08);
    EXPECT_GT(depth_gap / fitted, 0.15);
  }
}

// Walking away from the camera (synthetic:walk, frames 155-185: the back to
// the camera) lies beyond the yaw's half turn facing the camera; the fit
// stood side-on at its limit with the shoulders and elbows swapped (25-30
// cm off, median). Once the body has walked away for a few frames the yaw's
// window turns round: 1-3 cm.
TEST(SkeletonFitting, WalkingAwayTheFitTurnsItsBackToTheCamera) {
  JointScorer scorer;
  test::runPipeline("synthetic:walk", {}, [&](const FrameResult& r) {
    if (r.index >= 155 && r.skeleton.fitted) scorer.add(r.index, r.skeleton, *r.truth);
    return r.index < 185;
  });
  for (const auto& j : scorer.summary().joints) {
    if (!j.name.ends_with("_shoulder") && !j.name.ends_with("_elbow")) continue;
    SCOPED_TRACE(j.name);
    EXPECT_GT(j.visible, 20);
    EXPECT_LT(j.medianError(), 0.06);
  }
}

// Tracks a built-in clip and scores its frames from `first_scored` to
// `last_scored` (the clip's end by default), stopping there.
EvalSummary scoreClip(const std::string& clip, const ParamSet& params = {}, std::int64_t first_scored = 0,
                      std::int64_t last_scored = std::numeric_limits<std::int64_t>::max()) {
  JointScorer scorer;
  test::runPipeline("synthetic:" + clip, params, [&](const FrameResult& r) {
    if (r.index >= first_scored) scorer.add(r.index, r.skeleton, *r.truth);
    return r.index < last_scored;
  });
  return scorer.summary();
}

// The two hands' scores on `clip` over frames first..last (scoreClip).
std::vector<JointScore> handScores(const std::string& clip, const ParamSet& params, std::int64_t first,
                                   std::int64_t last) {
  std::vector<JointScore> hands;
  for (const JointScore& j : scoreClip(clip, params, first, last).joints)
    if (j.name == "left_hand" || j.name == "right_hand") hands.push_back(j);
  return hands;
}

// Turning on the spot (synthetic:turn, the back to the camera over frames
// 160-215), the yaw's window facing the camera stopped the fit side-on at its
// limit, and it came back round the way it went: the shoulders 20-33 cm off
// (median), the elbows 9-10. Where the fit stands at its window's limit the
// pose turned on into the back view is fitted too, and the window turns
// round with it: 1.8-2.5 cm. The reported yaw says so (the person turns
// toward the image's right first: negative, 90 being the image's left).
TEST(SkeletonFitting, TurningOnTheSpotTheFitGoesOnPastSideOn) {
  JointScorer scorer;
  int back_view = 0, turned_window = 0, facing_away = 0, toward_right = 0;
  test::runPipeline("synthetic:turn", {}, [&](const FrameResult& r) {
    if (r.index >= 160 && r.skeleton.fitted) scorer.add(r.index, r.skeleton, *r.truth);
    if (r.index >= 125 && r.index <= 135) toward_right += r.skeleton.fitted && r.skeleton.yaw < -45;  // -48 to -68
    if (r.index >= 170 && r.index <= 205) {
      ++back_view;
      turned_window += std::abs(r.skeleton.yaw_window_centre) == 180;
      facing_away += std::abs(r.skeleton.yaw) > 135;  // the person: 142-180 degrees round
    }
    return r.index < 215;
  });
  EXPECT_GT(turned_window, back_view * 9 / 10) << "of " << back_view << " frames";
  EXPECT_GT(facing_away, back_view * 9 / 10) << "of " << back_view << " frames";
  EXPECT_EQ(toward_right, 11);
  for (const auto& j : scorer.summary().joints) {
    if (!j.name.ends_with("_shoulder") && !j.name.ends_with("_elbow")) continue;
    SCOPED_TRACE(j.name);
    EXPECT_GT(j.visible, 40);
    EXPECT_LT(j.medianError(), 0.06);
  }
}

// The full body turning on the spot (synthetic:turn, default person) went
// back round at the first profile: side-on, the far hip lies behind the near
// leg, and held to the surface there it turned the body toward the camera
// (the shoulders were held only from the front already). The back view then
// came out as a front view with the hands swapped, 55 cm off, and the clip
// 11.1 cm. With the hips of a model with an upper body held only from the
// front too: the hands within 10 cm on 81-92% of their visible frames in
// 128-240, the clip 4.6 cm.
TEST(SkeletonFitting, FullBodyTurningOnTheSpotFollowsTheTurn) {
  ParamSet params;
  params.fitting.skeleton = "full";
  JointScorer scorer, window;  // the whole clip; frames 128-240
  test::runPipeline("synthetic:turn", params, [&](const FrameResult& r) {
    scorer.add(r.index, r.skeleton, *r.truth);
    if (r.index >= 128 && r.index <= 240) window.add(r.index, r.skeleton, *r.truth);
    return true;
  });
  for (const auto& j : window.summary().joints) {
    if (j.name != "left_hand" && j.name != "right_hand") continue;
    SCOPED_TRACE(j.name);
    EXPECT_GT(j.visible, 60);
    EXPECT_GT(j.within10(), 0.7);
  }
  EXPECT_LT(100 * scorer.summary().overall.meanError(), 7.0);
}

// At 1.80 m synthetic:turn's back view leaves the hand labels swapped, and
// the fit, facing the camera again, stays turned round with each hand 55 cm
// off to the clip's end: the hypothesis facing the camera with the labels
// exchanged, tried in the turned window, was held back toward the back view
// by the pull toward last frame's pose. Fitted anchored at its own start,
// it wins: every one of the last 20 frames within 10 cm.
TEST(SkeletonFitting, TurnedRoundTheSwappedHandsHypothesisIsFittedFromItsOwnStart) {
  ParamSet taller;
  taller.synthetic.height = 1.80;
  const EvalSummary end = scoreClip("turn", taller, 268);
  for (const auto& j : end.joints) {
    if (j.name != "head" && j.name != "left_hand" && j.name != "right_hand") continue;
    SCOPED_TRACE(j.name);
    EXPECT_GT(j.visible, 15);
    EXPECT_GT(j.within10(), 0.9);
  }
}

// After the arms uncross (synthetic:cross_arms from frame 215 on, arms hanging):
// both hands on their own side again. Before the hand-over the right hand
// was 54 cm off and the left 64 cm.
TEST(SkeletonFitting, HandsAreTheirOwnAgainAfterUncrossing) {
  const EvalSummary e = scoreClip("cross_arms", {}, 215);
  for (const auto& j : e.joints) {
    if (j.name != "left_hand" && j.name != "right_hand") continue;
    SCOPED_TRACE(j.name);
    EXPECT_GT(j.visible, 10);
    EXPECT_LT(j.medianError(), 0.06);
  }
}

// synthetic:cross_arms holds the forearms crossed on the chest (frames
// 130-190). The hands meet on the way there and the tracker's ids come back
// each on its own side, so the labels went with the wrong hands: each hand on
// the other, 26 cm off, or lost. Followed through the crossing, the labels
// change tracks, and once the tracks are lost the hands' extrapolator keeps
// them on the crossed forearms.
TEST(SkeletonFitting, CrossedHandsKeepTheirLabelsThroughTheCrossing) {
  for (const JointScore& j : handScores("cross_arms", {}, 130, 190)) {
    SCOPED_TRACE(j.name);
    EXPECT_GT(j.visible, 50);
    EXPECT_GT(j.within10(), 0.9);
  }
}

// At 1.90 m the crossing is lost (one hand's track dies while the hands are
// together) and, crossed on the chest, the hands have no extremum: the
// tracker moved both hand ids to the shoulders' bumps, and the hands sat
// there through the hold, 38-44 cm off. A track at a fitted shoulder is no
// hand (HandLabels.AShouldersBumpIsNoHand): the hands stay on the extrapolator.
TEST(SkeletonFitting, CrossedHandsDoNotGoToTheShoulders) {
  ParamSet params;
  params.synthetic.height = 1.90;
  for (const JointScore& j : handScores("cross_arms", params, 140, 190)) {
    SCOPED_TRACE(j.name);
    EXPECT_GT(j.visible, 40);
    EXPECT_LT(j.meanError(), 0.3);
  }
}

// synthetic:reach_forward stretches both arms toward the camera (frames
// 100-210). The yaw sways by 30-45 degrees there, and the turn-round
// hypothesis (facing the camera, hand labels exchanged, the arms crossed in
// front) scored lower in six frames, each hand then 30 cm off. A fit that has
// not turned side-on since it last faced the camera has not turned round.
TEST(SkeletonFitting, ReachingTowardTheCameraTheHandsKeepTheirSides) {
  for (const JointScore& j : handScores("reach_forward", {}, 100, 210)) {
    SCOPED_TRACE(j.name);
    EXPECT_GT(j.visible, 100);
    EXPECT_EQ(j.within10(), 1.0);
  }
}

// Turning on the spot (synthetic:turn) the back view is a coin toss: past
// the first profile the body is fitted either on into the back view with
// each hand on its own track (TurningOnTheSpotTheFitGoesOnPastSideOn), or
// back round as a front view with the hands swapped (docs/fitting.md).
// One draw of the person says little, so the guard counts draws: seeds 1-12
// at 1.75 m and seeds 1 and 2 at six other heights. A draw keeps its sides
// when each hand is seen on more than 60 of frames 128-240 and within 10 cm
// on more than half of those. Measured: 16 of 24 keep them, the clip's mean
// error 7.65 cm averaged over the draws (9.99 before the fit went on past
// side-on into the back view, TurningOnTheSpotTheFitGoesOnPastSideOn; with
// features.protrusions on, in session 13: 16 and 9.85 cm, other draws flip).
// The bounds sit about two spreads off (a change anywhere reshuffles the
// tosses: 8 +- 2.3 flips of 24, each some 10 cm over the clip). Before the
// far shoulder was held only from the front, the turn flipped at four of
// seven draws (1.80 m: left and right hand within 10 cm in 4% and 0% of
// frames 128-240; 77% and 61% after).
TEST(SkeletonFitting, TurningOnTheSpotMostDrawsKeepTheHandsSides) {
  std::vector<std::pair<double, int>> draws;
  for (int seed = 1; seed <= 12; ++seed) draws.emplace_back(1.75, seed);
  for (const double height : {1.60, 1.65, 1.70, 1.80, 1.85, 1.90})
    for (const int seed : {1, 2}) draws.emplace_back(height, seed);
  int kept = 0;
  double mean_error_sum = 0;
  std::string flipped;
  for (const auto& [height, seed] : draws) {
    ParamSet params;
    params.synthetic.height = height;
    params.synthetic.seed = seed;
    JointScorer scorer, window;  // the whole clip; frames 128-240
    test::runPipeline("synthetic:turn", params, [&](const FrameResult& r) {
      scorer.add(r.index, r.skeleton, *r.truth);
      if (r.index >= 128 && r.index <= 240) window.add(r.index, r.skeleton, *r.truth);
      return true;
    });
    bool sides = true;
    int hands = 0;
    for (const JointScore& j : window.summary().joints)
      if (j.name == "left_hand" || j.name == "right_hand") {
        ++hands;
        sides = sides && j.visible > 60 && j.within10() > 0.5;
      }
    EXPECT_EQ(hands, 2);
    kept += sides;
    if (!sides) flipped += " " + std::to_string(height).substr(0, 4) + "/" + std::to_string(seed);
    mean_error_sum += scorer.summary().overall.meanError();
  }
  EXPECT_GE(kept, 13) << "of " << draws.size() << " draws; flipped (height/seed):" << flipped;
  EXPECT_LT(100 * mean_error_sum / static_cast<double>(draws.size()), 9.5);
}

// Above the manual's 0.3 m search radius the fit fell off a cliff (55 cm
// mean on synthetic:still at 0.35 m): a long-lived bump just above the torso
// took the head, and a hand's id moved to a foot. Both rules are in the
// classifier now; the clip stays where the default puts it.
TEST(SkeletonFitting, AWiderTrackingSearchRadiusKeepsTheFit) {
  for (const double radius : {0.35, 0.5}) {
    SCOPED_TRACE(radius);
    ParamSet params;
    params.tracking.search_radius = radius;
    EXPECT_LT(100 * scoreClip("still", params).overall.meanError(), 6.5);
  }
}

// The lower body's scores for `names` on synthetic:still once the person
// stands (frame 120 on), each joint seen on at least 40 frames; the person
// `height` metres tall.
std::vector<JointScore> standingLowerBody(std::initializer_list<std::string_view> names, double height = 1.75) {
  ParamSet params;
  params.fitting.skeleton = "lower";
  params.synthetic.height = height;
  std::vector<JointScore> out;
  for (const JointScore& j : scoreClip("still", params, 120).joints)
    if (std::find(names.begin(), names.end(), j.name) != names.end()) {
      EXPECT_GT(j.visible, 40) << j.name;
      out.push_back(j);
    }
  EXPECT_EQ(out.size(), names.size());
  return out;
}

// The lower body has no head to hold its size up: without the size prior
// it shrank to the limit (0.75) on a person standing still, the pelvis and
// hips 25-28 cm off, the torso 33 cm (measured with the prior: 9-15 cm).
TEST(SkeletonFitting, TheLowerBodyKeepsItsSize) {
  for (const JointScore& j : standingLowerBody({"pelvis", "left_hip", "right_hip"})) EXPECT_LT(100 * j.meanError(), 16.0) << j.name;
}

// The knees' path (the foot's, from the toes, cut at half its length)
// ends below them: drawn back along it, they pulled the lower body down.
// Standing (from frame 120), medians before: knees 5.3 and 5.8 cm, torso
// 10.7; with the pull along the path dropped past its end 4.4, 4.1, 8.4.
TEST(SkeletonFitting, TheKneesAreNotDrawnDownTheirFootsPath) {
  for (const JointScore& j : standingLowerBody({"left_knee", "right_knee", "torso"}))
    EXPECT_LT(100 * j.medianError(), j.name == "torso" ? 9.5 : 5.0) << j.name;
}

// The lower body has no head to tell the sides by: at 1.70 m the feet's
// labels came out swapped at the turn to the camera and the fit stayed
// side-on (still: 18.7 cm). A foot label clearly across the body now gives
// way to a free foot on its side there too (7.5 cm).
TEST(SkeletonFitting, TheLowerBodysFeetLabelsGiveWayAcrossTheBody) {
  ParamSet params;
  params.fitting.skeleton = "lower";
  params.synthetic.height = 1.70;
  const EvalSummary e = scoreClip("still", params);
  EXPECT_LT(100 * e.overall.meanError(), 10.0);
}

// The lower body has no head to take its size from; held near the
// reference body's by the prior, a 1.90 m person was fitted at 0.96
// (standing: pelvis and hips 13-15 cm low, the torso 17 cm). The feet's
// geodesic distance from the centre gives the size (pelvis 6.4 cm, hips
// 5.0-5.1, torso 6.9).
TEST(SkeletonFitting, TheLowerBodyTakesItsSizeFromTheFeet) {
  for (const JointScore& j : standingLowerBody({"pelvis", "left_hip", "right_hip", "torso"}, 1.90))
    EXPECT_LT(100 * j.meanError(), j.name == "torso" ? 11.0 : 9.0) << j.name;
}

// Walking in side-on, the lower body tells the feet by its own yaw only: at
// 1.90 m both labels came out across the body and stayed, since a foot
// label gives way only to a free foot (standing: left and right foot 30 and
// 35 cm off). Facing the camera with the toes toward it, the two are
// exchanged (4.9 and 4.3 cm).
TEST(SkeletonFitting, TheLowerBodysSwappedFeetAreExchangedFacingTheCamera) {
  for (const JointScore& j : standingLowerBody({"left_foot", "right_foot"}, 1.90))
    EXPECT_LT(100 * j.meanError(), 8.0) << j.name;
}

// Walking in side-on, a person 1.60 m tall shows the leading leg first: the
// skeleton, put on it, stayed there (frames 33-45, every joint 70-80 cm
// off) until the head came. It now waits for a head label.
TEST(SkeletonFitting, WalkingInTheSkeletonWaitsForTheHead) {
  ParamSet params;
  params.synthetic.height = 1.60;
  int fitted = 0;
  test::runPipeline("synthetic:still", params, [&](const FrameResult& r) {
    if (!r.skeleton.fitted) return true;
    ++fitted;
    double sum = 0;
    int n = 0;
    for (const SkeletonJoint& joint : r.skeleton.joints)
      for (const JointTruth& gt : r.truth->joints)
        if (gt.name == joint.name && gt.visible) {
          sum += (joint.position - gt.position).norm();
          ++n;
        }
    EXPECT_LT(n > 0 ? sum / n : 0.0, 0.20) << "frame " << r.index;
    return true;
  });
  EXPECT_GT(fitted, 100);
}

// Walking in, the head shows about ten frames before its track has lived the
// head's lifetime. A young head (TrackClassifier::kYoungHeadAge frames) starts
// the skeleton, reported inferred until the lifetime; at 1.90 m a young id
// moved to the shoulder and took the label with it (held: 1.90 m, 6.2 ->
// 6.9 cm), so a young label is chosen again each frame.
// synthetic:still (walks in side-on, then stands) for a person `height` tall.
void runStill(double height, const std::function<bool(const FrameResult&)>& on_frame) {
  ParamSet params;
  params.synthetic.height = height;
  test::runPipeline("synthetic:still", params, on_frame);
}

TEST(SkeletonFitting, WalkingInTheHeadIsShownBeforeItsLifetime) {
  for (const double height : {1.75, 1.90}) {
    SCOPED_TRACE(height);
    int inferred_heads = 0, first_tracked_head = -1;
    runStill(height, [&](const FrameResult& r) {
      if (!r.skeleton.fitted) return true;
      const SkeletonJoint* head = r.skeleton.find("head");
      const JointTruth* truth = truthOf(r, "head");
      if (head->state == JointState::Tracked) {
        first_tracked_head = r.index;
        return false;
      }
      EXPECT_EQ(head->state, JointState::Inferred) << "frame " << r.index;
      EXPECT_LT((head->position - truth->position).norm(), 0.10) << "frame " << r.index;
      ++inferred_heads;
      return true;
    });
    EXPECT_GE(inferred_heads, 5);  // 7 at 1.75 m (frames 40-46), 10 at 1.90
    EXPECT_GT(first_tracked_head, 0);
  }
}

// A hand no track has been labelled with yet is not made up (inferred):
// walking in side-on, the far hand hung in front of the torso in the pose,
// and the hands' extrapolator (foremost body point) put it on the near side,
// 57-61 cm off (synthetic:still, frames 47-50).
TEST(SkeletonFitting, AHandNotSeenYetIsNotMadeUp) {
  for (const double height : {1.75, 1.90}) {
    SCOPED_TRACE(height);
    runStill(height, [&](const FrameResult& r) {
      if (r.index > 70) return false;
      for (const char* name : {"left_hand", "right_hand"}) {
        const SkeletonJoint* hand = r.skeleton.find(name);
        const JointTruth* truth = truthOf(r, name);
        if (!r.skeleton.fitted || hand->state != JointState::Inferred || !truth->visible) continue;
        EXPECT_LT((hand->position - truth->position).norm(), 0.30) << name << ", frame " << r.index;
      }
      return true;
    });
  }
}

// Regression guards at the accuracy reached (see docs/accuracy.md), not the
// issue's targets, which are not met yet. Detection is below 100% because the
// skeleton waits for the head while the person walks in (4-5% of frames).
TEST(SkeletonFitting, SyntheticAccuracyDoesNotRegress) {
  // turn is guarded over 24 draws (TurningOnTheSpotMostDrawsKeepTheHandsSides):
  // at any one draw it is a coin toss.
  for (const auto& [clip, max_mean_cm] : {std::pair{"still", 3.6}, {"t_pose", 3.7}, {"wave_right", 4.2}}) {
    SCOPED_TRACE(clip);
    const EvalSummary e = scoreClip(clip);
    EXPECT_LT(100 * e.overall.meanError(), max_mean_cm);
    EXPECT_GT(e.overall.detectionRate(), 0.93);
    EXPECT_GE(e.first_full_skeleton, 0);
  }
}

// The full body on a person standing still (measured 5.5 cm; 10.5 before
// foot labels gave way across the body, the right foot never tracked).
TEST(SkeletonFitting, FullBodyStandingStillHasBothFeet) {
  ParamSet params;
  params.fitting.skeleton = "full";
  const EvalSummary e = scoreClip("still", params);
  EXPECT_LT(100 * e.overall.meanError(), 6.5);
  EXPECT_GE(e.first_full_skeleton, 0);
  for (const auto& joint : e.joints)
    if (joint.name == "left_foot" || joint.name == "right_foot") {
      SCOPED_TRACE(joint.name);
      EXPECT_GT(joint.detected, joint.visible / 2);
      EXPECT_LT(100 * joint.meanError(), 10.0);
    }
}

}  // namespace
}  // namespace opensf
