// The synthetic scene: ground truth consistent with the rendered depth, body
// proportions held in every frame, an empty first frame, bit-for-bit
// determinism, sensor artefacts matching their parameters, clip parsing.
#include <cmath>
#include <fstream>
#include <map>

#include <Eigen/LU>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/recording.h"
#include "core/params/param_table.h"
#include "core/pipeline/param_set.h"
#include "core/sources/recording_source.h"
#include "core/sources/source_factory.h"
#include "core/synthetic/kinect_sensor_model.h"
#include "core/synthetic/synthetic_source.h"
#include "core/util/error.h"
#include "test_support.h"

namespace opensf {
namespace {

SyntheticParams smallParams() {
  SyntheticParams p;
  p.resolution = "320x240";  // a quarter of the pixels: the tests stay fast under ASan
  return p;
}

SyntheticParams cleanParams() {
  SyntheticParams p = smallParams();
  p.quantization = false;
  p.noise = 0;
  p.shadows = false;
  p.edge_noise = 0;
  p.dropout_rate = 0;
  return p;
}

// A frame in the middle of a clip, after the entrance.
std::int64_t posedFrame(const MotionClip& clip) { return clip.frameCount() * 3 / 5; }

const JointTruth& joint(const Frame& frame, const std::string& name) {
  for (const auto& j : frame.truth->joints)
    if (j.name == name) return j;
  throw std::runtime_error("no joint " + name);
}

TEST(Synthetic, JointNamesAreTheSixteenSnakeCaseNames) {
  auto source = openSyntheticSource("synthetic:still", smallParams());
  Frame frame;
  source->render(posedFrame(source->clip()), frame);
  ASSERT_TRUE(frame.truth.has_value());
  std::vector<std::string> names;
  for (const auto& j : frame.truth->joints) names.push_back(j.name);
  const std::vector<std::string> expected = {
      "head", "neck", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_hand", "right_hand",
      "torso", "pelvis", "left_hip", "right_hip", "left_knee", "right_knee", "left_foot", "right_foot"};
  EXPECT_EQ(names, expected);
}

TEST(Synthetic, PersonFacingTheCameraHasHisRightHandOnTheImageLeft) {
  auto source = openSyntheticSource("synthetic:t_pose", smallParams());
  Frame frame;
  source->render(posedFrame(source->clip()), frame);
  EXPECT_LT(joint(frame, "right_hand").pixel.x(), joint(frame, "left_hand").pixel.x());
  EXPECT_LT(joint(frame, "right_hand").position.x(), joint(frame, "left_hand").position.x());
  EXPECT_LT(joint(frame, "head").pixel.y(), joint(frame, "pelvis").pixel.y()) << "y is down";
  EXPECT_LT(joint(frame, "pelvis").pixel.y(), joint(frame, "left_foot").pixel.y());
}

TEST(Synthetic, VisibleJointsProjectInsideThePersonMask) {
  for (const char* clip : {"wave_right", "cross_arms", "squat", "turn", "reach_forward"}) {
    SCOPED_TRACE(clip);
    auto source = openSyntheticSource(std::string("synthetic:") + clip, smallParams());
    const std::int64_t n = source->frameCount();
    int visible = 0;
    for (std::int64_t i : {n / 2, n * 3 / 5, n * 4 / 5}) {
      Frame frame;
      source->render(i, frame);
      const cv::Mat1b& mask = frame.truth->person_mask;
      ASSERT_EQ(mask.size(), frame.depth.size());
      for (const auto& j : frame.truth->joints) {
        if (!j.visible) continue;
        ++visible;
        const int u = static_cast<int>(std::lround(j.pixel.x()));
        const int v = static_cast<int>(std::lround(j.pixel.y()));
        ASSERT_TRUE(u >= 0 && v >= 0 && u < mask.cols && v < mask.rows) << j.name;
        EXPECT_EQ(mask(v, u), 255) << j.name << " at frame " << i;
        // The joint lies inside the body: behind the surface seen at its pixel.
        const float surface_m = source->renderer().depth()(v, u);
        EXPECT_LE(surface_m, j.position.z() + 0.01f) << j.name;
      }
    }
    EXPECT_GT(visible, 20) << "most joints of a person in full view are visible";
  }
}

TEST(Synthetic, LimbsKeepTheirLengthsInEveryFrame) {
  SyntheticParams params = smallParams();
  params.height = 1.62;
  const BodyDimensions d = BodyDimensions::fromHeight(params.height, params.build);
  const std::vector<std::tuple<Joint, Joint, double>> bones = {
      {Joint::LeftShoulder, Joint::LeftElbow, d.upper_arm},  {Joint::RightShoulder, Joint::RightElbow, d.upper_arm},
      {Joint::LeftElbow, Joint::LeftHand, d.lower_arm},      {Joint::RightElbow, Joint::RightHand, d.lower_arm},
      {Joint::LeftHip, Joint::LeftKnee, d.thigh},            {Joint::RightHip, Joint::RightKnee, d.thigh},
      {Joint::LeftKnee, Joint::LeftFoot, d.shin},            {Joint::RightKnee, Joint::RightFoot, d.shin},
      {Joint::Pelvis, Joint::Torso, d.pelvis_to_torso},      {Joint::Torso, Joint::Neck, d.torso_to_neck}};
  EXPECT_NEAR(d.upper_arm, 0.186 * 1.62, 1e-9);
  EXPECT_NEAR(d.thigh + d.shin + d.ankle_height, 0.53 * 1.62, 1e-9) << "hip height of a standing person";
  // Pose only (no rendering): every frame of every clip is cheap to check.
  for (const auto& clip : builtinClips()) {
    SCOPED_TRACE(clip.name);
    for (std::int64_t i = 0; i < clip.frameCount(); ++i) {
      const PosedBody body = poseBody(d, clip.poseAtFrame(i));
      for (const auto& [a, b, length] : bones)
        ASSERT_NEAR((body.joint(a) - body.joint(b)).norm(), length, 1e-4)
            << jointName(a) << "-" << jointName(b) << " frame " << i;
      // Both feet on or above the floor, one of them on it.
      const float lowest = std::min(body.joint(Joint::LeftFoot).y(), body.joint(Joint::RightFoot).y());
      ASSERT_NEAR(lowest, d.ankle_height, 1e-4) << "frame " << i;
    }
  }
}

TEST(Synthetic, RenderedJointsAreTheBodyInCameraCoordinates) {
  // The truth in a Frame is the posed body seen by the camera (metres), and
  // pixels are its projection.
  auto source = openSyntheticSource("synthetic:wave_left", smallParams());
  Frame frame;
  const std::int64_t i = posedFrame(source->clip());
  source->render(i, frame);
  const PosedBody body = source->bodyAt(i);
  const CameraIntrinsics& camera = source->info().intrinsics;
  for (int k = 0; k < kJointCount; ++k) {
    const JointTruth& j = frame.truth->joints[k];
    EXPECT_LT((j.position - source->renderer().worldToCamera(body.joints[k])).norm(), 1e-6f);
    EXPECT_LT((j.pixel - camera.project(j.position)).norm(), 1e-4f);
    EXPECT_GT(j.position.z(), 1.5f);
    EXPECT_LT(j.position.z(), 4.0f);
  }
}

// On an ellipsoid's surface: the point's coordinates in its semi-axes have norm 1.
bool onSomeEllipsoid(const PosedBody& body, const Eigen::Vector3f& p) {
  for (const Ellipsoid& e : body.ellipsoids)
    if (std::abs((e.axes.inverse() * (p - e.centre)).norm() - 1.0f) < 1e-3f) return true;
  return false;
}

TEST(Synthetic, ExtremitiesAreWhereHeadHandsAndFeetEnd) {
  // The head top, hand tips and toes lie on the surface, beyond their joint
  // (seen from the pelvis): where a geodesic extremum is, not the joint centre.
  auto source = openSyntheticSource("synthetic:t_pose", smallParams());
  Frame frame;
  const std::int64_t i = posedFrame(source->clip());
  source->render(i, frame);
  const PosedBody body = source->bodyAt(i);
  ASSERT_EQ(frame.truth->extremities.size(), static_cast<std::size_t>(kExtremityCount));
  const Eigen::Vector3f pelvis = body.joint(Joint::Pelvis);
  for (int k = 0; k < kExtremityCount; ++k) {
    const auto e = static_cast<Extremity>(k);
    const JointTruth& t = frame.truth->extremities[k];
    SCOPED_TRACE(t.name);
    EXPECT_EQ(t.name, extremityName(e));
    EXPECT_LT((t.position - source->renderer().worldToCamera(body.extremity(e))).norm(), 1e-6f);
    EXPECT_TRUE(onSomeEllipsoid(body, body.extremity(e)));
    const Eigen::Vector3f& joint = body.joint(extremityJoint(e));
    const float beyond = (body.extremity(e) - pelvis).norm() - (joint - pelvis).norm();
    EXPECT_GT(beyond, 0.05f);  // the toe points forward, the head top and hand tips outward
    EXPECT_LT((body.extremity(e) - joint).norm(), 0.25f);
    EXPECT_TRUE(t.visible);  // standing in the T pose, facing the camera
  }
  EXPECT_GT(body.extremity(Extremity::HeadTop).y(), body.joint(Joint::Head).y() + 0.1f);
  // The empty room: nothing visible.
  source->render(0, frame);
  for (const JointTruth& t : frame.truth->extremities) EXPECT_FALSE(t.visible) << t.name;
}

TEST(Synthetic, HandTipBehindTheBodyIsNotVisible) {
  // Turning, the person is side-on at times: the far hand is behind the
  // torso then while the near one is seen.
  auto source = openSyntheticSource("synthetic:turn", smallParams());
  Frame frame;
  int one_hidden = 0, both_seen = 0;
  for (std::int64_t i = 1; i < source->info().frame_count; i += 3) {
    source->render(i, frame);
    const auto& tips = frame.truth->extremities;
    const bool left = tips[static_cast<int>(Extremity::LeftHandTip)].visible;
    const bool right = tips[static_cast<int>(Extremity::RightHandTip)].visible;
    one_hidden += left != right;
    both_seen += left && right;
  }
  EXPECT_GT(one_hidden, 5);
  EXPECT_GT(both_seen, 5);
}

TEST(Synthetic, EveryClipStartsWithTheEmptyRoom) {
  const SyntheticParams params = smallParams();
  const DepthRenderer room(syntheticCamera(params));
  for (const auto& info : syntheticClips()) {
    SCOPED_TRACE(info.name);
    SyntheticParams with_second = params;
    with_second.second_person = true;
    auto source = openSyntheticSource("synthetic:" + info.name, with_second);
    Frame frame;
    ASSERT_TRUE(source->read(frame));
    EXPECT_EQ(frame.index, 0);
    EXPECT_EQ(cv::countNonZero(frame.truth->person_mask), 0);
    // No person depth: the true depth of frame 0 is the room's, everywhere.
    EXPECT_EQ(cv::norm(source->renderer().depth(), room.depth(), cv::NORM_INF), 0.0);
    for (const auto& j : frame.truth->joints) EXPECT_FALSE(j.visible) << j.name;
    // And the person does come in.
    source->render(posedFrame(source->clip()), frame);
    EXPECT_GT(cv::countNonZero(frame.truth->person_mask), 2000);
  }
}

TEST(Synthetic, FirstFrameBackgroundSubtractionFindsThePerson) {
  // What the tracker's segmenter does (first frame as background, 15 cm
  // threshold, largest blob) recovers the true silhouette despite the
  // sensor artefacts: the scene works like a real sensor for it. (With the
  // second person on, the two silhouettes can touch and merge into one blob,
  // as they would on a real sensor, so this checks one person.)
  SyntheticParams params = smallParams();
  auto source = openSyntheticSource("synthetic:wave_right", params);
  Frame background, frame;
  source->render(0, background);
  source->render(posedFrame(source->clip()), frame);
  cv::Mat1f now, before;
  frame.depth.convertTo(now, CV_32F, 0.001);
  background.depth.convertTo(before, CV_32F, 0.001);
  cv::Mat1b foreground = (now > 0) & ((before - now > 0.15f) | (before == 0));
  cv::Mat1i labels;
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(foreground, labels, stats, centroids, 4);
  int largest = 0;
  for (int k = 1; k < n; ++k)
    if (largest == 0 || stats.at<int>(k, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA)) largest = k;
  ASSERT_GT(largest, 0);
  const cv::Mat1b blob = labels == largest;
  const cv::Mat1b& truth = frame.truth->person_mask;
  const double overlap = cv::countNonZero(blob & truth);
  const double iou = overlap / cv::countNonZero(blob | truth);
  EXPECT_GT(iou, 0.8) << "largest foreground blob vs the true person mask; precision "
                      << overlap / cv::countNonZero(blob) << " recall " << overlap / cv::countNonZero(truth);
}

TEST(Synthetic, SameSeedSameFramesAndSeekEqualsSequentialRead) {
  SyntheticParams params = smallParams();
  params.seed = 42;
  params.second_person = true;
  auto a = openSyntheticSource("synthetic:kick", params);
  auto b = openSyntheticSource("synthetic:kick", params);
  std::vector<Frame> sequential;
  for (int i = 0; i < 6; ++i) {
    Frame f;
    ASSERT_TRUE(a->read(f));
    sequential.push_back(f);
  }
  for (int i : {5, 2, 0, 3}) {
    b->seek(i);
    EXPECT_EQ(b->position(), i);
    Frame f;
    ASSERT_TRUE(b->read(f));
    EXPECT_EQ(f.index, i);
    EXPECT_EQ(cv::norm(f.depth, sequential[i].depth, cv::NORM_INF), 0.0) << "frame " << i;
    EXPECT_EQ(cv::norm(f.truth->person_mask, sequential[i].truth->person_mask, cv::NORM_INF), 0.0);
    EXPECT_DOUBLE_EQ(f.timestamp, i / 30.0);
  }
  // Frames are values: reading the next one leaves a kept (shared) one alone.
  Frame kept;
  b->seek(4);
  b->read(kept);
  const cv::Mat1w shared = kept.depth;
  b->read(kept);
  EXPECT_EQ(cv::norm(shared, sequential[4].depth, cv::NORM_INF), 0.0);
  params.seed = 43;
  auto c = openSyntheticSource("synthetic:kick", params);
  c->seek(5);
  Frame f;
  c->read(f);
  EXPECT_GT(cv::norm(f.depth, sequential[5].depth, cv::NORM_L1), 0.0) << "another seed, other noise";
  EXPECT_THROW(c->seek(-1), Error);
  EXPECT_THROW(c->seek(c->frameCount()), Error);
}

TEST(Synthetic, EveryClipPlaysToItsEnd) {
  for (const auto& info : syntheticClips()) {
    SCOPED_TRACE(info.name);
    EXPECT_GT(info.frame_count, 90) << "long enough to walk in";
    EXPECT_DOUBLE_EQ(info.fps, 30.0);
    EXPECT_FALSE(info.description.empty());
    auto source = openSyntheticSource("synthetic:" + info.name, smallParams());
    EXPECT_EQ(source->frameCount(), info.frame_count);
    source->seek(info.frame_count - 2);
    Frame frame;
    ASSERT_TRUE(source->read(frame));
    ASSERT_TRUE(source->read(frame));
    EXPECT_EQ(frame.index, info.frame_count - 1);
    EXPECT_FALSE(source->read(frame)) << "the stream ends after the last frame";
  }
  EXPECT_EQ(openSource("synthetic")->info().frame_count, builtinClip("demo").frameCount()) << "default is demo";
}

TEST(Synthetic, OpenSourceUsesTheGivenParameters) {
  ParamSet params;
  ParamTable(params).setFromText("synthetic.resolution=320x240");
  auto source = openSource("synthetic:still", params);
  EXPECT_EQ(source->info().kind, "synthetic");
  EXPECT_EQ(source->info().intrinsics, CameraIntrinsics::kinectV1(320, 240));
  EXPECT_TRUE(source->info().has_truth);
  EXPECT_TRUE(source->seekable());
  EXPECT_EQ(openSource("synthetic:still")->info().intrinsics.width, 640);
  EXPECT_THROW(openSource("synthetic:no_such_clip"), Error);
  bool listed = false;
  for (const auto& k : sourceKinds()) listed |= k.syntax == "synthetic[:CLIP]";
  EXPECT_TRUE(listed);
}

TEST(SyntheticRenderer, CapsuleAndEllipsoidHaveTheirExactDepthAndSize) {
  const DepthRenderer renderer(CameraIntrinsics::kinectV1(640, 480));
  DepthRenderer r = renderer;
  // A horizontal capsule 2 m ahead of the camera (camera height 1 m, level),
  // and a sphere-shaped ellipsoid beside it.
  PosedBody body;
  body.capsules.push_back({{-0.3f, 1.0f, 2.0f}, {0.0f, 1.0f, 2.0f}, 0.1f});
  body.ellipsoids.push_back({{0.5f, 1.0f, 2.5f}, Eigen::Matrix3f::Identity() * 0.2f});
  r.beginFrame();
  r.drawBody(body, 7);
  const CameraIntrinsics& c = r.camera();
  const Eigen::Vector2f mid = c.project(r.worldToCamera({-0.15f, 1.0f, 2.0f}));
  EXPECT_NEAR(r.depth()(std::lround(mid.y()), std::lround(mid.x())), 1.9f, 2e-3f) << "front of the capsule";
  const Eigen::Vector2f centre = c.project(r.worldToCamera({0.5f, 1.0f, 2.5f}));
  // The ray through the centre meets the sphere |c| - r along the ray.
  const Eigen::Vector3f sphere_centre = r.worldToCamera({0.5f, 1.0f, 2.5f});
  const float expected_z = (sphere_centre.norm() - 0.2f) * sphere_centre.z() / sphere_centre.norm();
  EXPECT_NEAR(r.depth()(std::lround(centre.y()), std::lround(centre.x())), expected_z, 2e-3f) << "front of the sphere";
  // The capsule's silhouette is about 2 r f / z pixels tall.
  int tall = 0;
  for (int v = 0; v < c.height; ++v) tall += r.labels()(v, std::lround(mid.x())) == 7;
  EXPECT_NEAR(tall, 2 * 0.1 * c.fx / 2.0, 2.0);
  // Everything else is still the room.
  EXPECT_EQ(r.labels()(10, 10), DepthRenderer::kRoomLabel);
  EXPECT_EQ(r.depth()(10, 10), renderer.depth()(10, 10));
}

// Sensor model on a flat wall facing the camera: one depth everywhere.
cv::Mat1f flatWall(const CameraIntrinsics& camera, float z) { return cv::Mat1f(camera.height, camera.width, z); }

TEST(SyntheticSensor, DropoutFractionMatchesTheRate) {
  const CameraIntrinsics camera = CameraIntrinsics::kinectV1(320, 240);
  for (double rate : {0.0, 0.01, 0.1}) {
    SyntheticParams p = cleanParams();
    p.dropout_rate = rate;
    KinectSensorModel sensor(camera, p);
    cv::Mat1w out;
    sensor.apply(flatWall(camera, 2.0f), frameSeed(7, 3), out);
    const double lost = 1.0 - cv::countNonZero(out) / static_cast<double>(out.total());
    // Binomial: sigma = sqrt(r (1 - r) / n) < 0.002 for n = 76800.
    EXPECT_NEAR(lost, rate, 0.006) << "rate " << rate;
  }
}

TEST(SyntheticSensor, QuantisationStepGrowsWithDistanceSquared) {
  EXPECT_NEAR(kinectDepthStep(2.0), 0.0115, 0.0005);
  EXPECT_NEAR(kinectDepthStep(4.0), 0.046, 0.001);
  const CameraIntrinsics camera = CameraIntrinsics::kinectV1(320, 240);
  SyntheticParams p = cleanParams();
  p.quantization = true;
  KinectSensorModel sensor(camera, p);
  for (double z : {1.0, 2.0, 3.0, 4.0}) {
    // A slanted ramp of true depths around z: the distinct output levels are
    // one quantisation step apart.
    cv::Mat1f ramp(1, 2000);
    for (int u = 0; u < ramp.cols; ++u) ramp(0, u) = static_cast<float>(z - 0.1 + 0.2 * u / ramp.cols);
    const CameraIntrinsics row_camera{2000, 1, 575.8, 575.8, 999.5, 0};
    KinectSensorModel row_sensor(row_camera, p);
    cv::Mat1w out;
    row_sensor.apply(ramp, 1, out);
    std::vector<int> levels;
    for (int u = 0; u < out.cols; ++u)
      if (levels.empty() || levels.back() != out(0, u)) levels.push_back(out(0, u));
    ASSERT_GE(levels.size(), 3u);
    double mean_gap = 0;
    for (std::size_t k = 1; k < levels.size(); ++k) mean_gap += levels[k] - levels[k - 1];
    mean_gap /= 1000.0 * (levels.size() - 1);
    EXPECT_NEAR(mean_gap, kinectDepthStep(z), 0.15 * kinectDepthStep(z)) << "at " << z << " m";
  }
  // Without quantisation and noise the depth is exact to the millimetre.
  KinectSensorModel clean(camera, cleanParams());
  cv::Mat1w out;
  clean.apply(flatWall(camera, 2.3456f), 1, out);
  EXPECT_EQ(out(10, 10), 2346);
}

TEST(SyntheticSensor, NoiseStandardDeviationFollowsTheDisparityNoise) {
  const CameraIntrinsics camera = CameraIntrinsics::kinectV1(320, 240);
  SyntheticParams p = cleanParams();
  p.noise = 0.3;
  KinectSensorModel sensor(camera, p);
  cv::Mat1w out;
  const double z = 2.0;
  sensor.apply(flatWall(camera, static_cast<float>(z)), frameSeed(1, 1), out);
  cv::Scalar mean, stddev;
  cv::meanStdDev(out, mean, stddev);
  // sigma_z = z^2 sigma_d / (f b).
  const double expected_mm = 1000 * z * z * p.noise / (kKinectDisparityFocalPx * kKinectBaseline);
  EXPECT_NEAR(stddev[0], expected_mm, 0.1 * expected_mm);
  EXPECT_NEAR(mean[0], 1000 * z, 2.0);
}

TEST(SyntheticSensor, RangeLimitsGiveNoReading) {
  const CameraIntrinsics camera = CameraIntrinsics::kinectV1(320, 240);
  KinectSensorModel sensor(camera, cleanParams());
  cv::Mat1w out;
  sensor.apply(flatWall(camera, 0.4f), 1, out);
  EXPECT_EQ(cv::countNonZero(out), 0);
  sensor.apply(flatWall(camera, 4.8f), 1, out);
  EXPECT_EQ(cv::countNonZero(out), 0);
  sensor.apply(flatWall(camera, 4.4f), 1, out);
  EXPECT_EQ(cv::countNonZero(out), static_cast<int>(out.total()));
}

TEST(SyntheticSensor, ProjectorShadowLiesLeftOfAForegroundEdge) {
  // A near box in front of a far wall: the shadow band on the box's left is
  // f b (1/z_near - 1/z_far) pixels wide; nothing is lost on its right.
  const CameraIntrinsics camera = CameraIntrinsics::kinectV1(320, 240);
  SyntheticParams p = cleanParams();
  p.shadows = true;
  KinectSensorModel sensor(camera, p);
  cv::Mat1f depth = flatWall(camera, 4.0f);
  depth(cv::Rect(140, 80, 40, 80)).setTo(2.0f);
  cv::Mat1w out;
  sensor.apply(depth, 1, out);
  const double width = camera.fx * kKinectBaseline * (1 / 2.0 - 1 / 4.0);
  int lost_left = 0, lost_right = 0;
  for (int u = 100; u < 140; ++u) lost_left += out(120, u) == 0;
  for (int u = 180; u < 220; ++u) lost_right += out(120, u) == 0;
  EXPECT_NEAR(lost_left, width, 1.0);
  EXPECT_EQ(lost_right, 0);
  EXPECT_EQ(out(120, 160), 2000) << "the box itself is lit";
  // Switched off: no shadow.
  KinectSensorModel no_shadow(camera, cleanParams());
  no_shadow.apply(depth, 1, out);
  EXPECT_EQ(cv::countNonZero(out), static_cast<int>(out.total()));
}

TEST(SyntheticSensor, RaggedEdgesOnlyTouchDepthEdges) {
  const CameraIntrinsics camera = CameraIntrinsics::kinectV1(320, 240);
  SyntheticParams p = cleanParams();
  p.edge_noise = 1.0;
  KinectSensorModel sensor(camera, p);
  cv::Mat1f depth = flatWall(camera, 4.0f);
  const cv::Rect box(140, 80, 40, 80);
  depth(box).setTo(2.0f);
  cv::Mat1w out;
  sensor.apply(depth, frameSeed(3, 9), out);
  int changed = 0, changed_away_from_edges = 0;
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      const int expected = std::lround(depth(v, u) * 1000);
      if (out(v, u) == expected) continue;
      ++changed;
      const cv::Rect grown(box.x - 1, box.y - 1, box.width + 2, box.height + 2);
      const cv::Rect shrunk(box.x + 1, box.y + 1, box.width - 2, box.height - 2);
      if (!grown.contains({u, v}) || shrunk.contains({u, v})) ++changed_away_from_edges;
    }
  EXPECT_GT(changed, 2 * (box.width + box.height));
  EXPECT_EQ(changed_away_from_edges, 0);
}

TEST(SyntheticClip, BadJsonNamesTheFileAndTheField) {
  auto message = [](const std::string& text) {
    try {
      parseMotionClip(text, "my_clip.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  auto expectMentions = [](const std::string& m, const std::string& what) {
    EXPECT_NE(m.find("my_clip.json"), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  expectMentions(message("{\"keys\": [ {\"dt\": 0, "), "not valid JSON");
  expectMentions(message("{\"keys\": [{\"dt\": 0, \"pose\": {\"right_elbow\": \"bent\"}}]}"), "keys[0].pose.right_elbow");
  expectMentions(message("{\"keys\": [{\"dt\": 0, \"pose\": {\"right_elbo\": 3}}]}"), "keys[0].pose.right_elbo");
  expectMentions(message("{\"keys\": [{\"dt\": 0}, {\"pose\": {}}]}"), "keys[1].dt");
  expectMentions(message("{\"keys\": [{\"dt\": 0}, {\"dt\": -1}]}"), "keys[1].dt");
  expectMentions(message("{\"keys\": [{\"dt\": 0, \"gait\": \"run\"}]}"), "keys[0].gait");
  expectMentions(message("{\"keys\": []}"), "keys");
  expectMentions(message("{\"name\": \"x\"}"), "keys");
  expectMentions(message("{\"keys\": [{\"dt\": 0}], \"fsp\": 30}"), "fsp");
  expectMentions(message("{\"entry\": {\"z\": 9}, \"keys\": []}"), "entry.z");
  expectMentions(message("[1, 2]"), "top level");
}

TEST(SyntheticClip, UserClipFromAFile) {
  test::TempDir dir("opensf-clip");
  const auto file = dir / "hello.json";
  std::ofstream(file) << R"({"description": "mine", "entry": {"x": 0.3},
    "keys": [{"dt": 0.5, "pose": {"right_shoulder_abduct": 90, "right_elbow": 0}}], "hold": 1})";
  auto source = openSyntheticSource("synthetic:" + file.string(), smallParams());
  EXPECT_EQ(source->clip().name, "hello");
  EXPECT_EQ(source->clip().description, "mine");
  // Entrance: 0.3 s standing, 2.9 m at 1.1 m/s, 0.7 s turning; then 0.5 s and a 1 s hold.
  EXPECT_EQ(source->frameCount(), std::lround((0.3 + 2.9 / 1.1 + 0.7 + 0.5 + 1.0) * 30) + 1);
  const BodyPose last = source->clip().poseAtFrame(source->frameCount() - 1);
  EXPECT_DOUBLE_EQ(last[PoseField::RightShoulderAbduct], 90);
  EXPECT_DOUBLE_EQ(last[PoseField::X], 0.3);
  EXPECT_DOUBLE_EQ(last[PoseField::Yaw], 0);
  try {
    openSyntheticSource("synthetic:" + (dir / "missing.json").string(), smallParams());
    FAIL() << "opened a missing clip";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
  }
}

TEST(SyntheticClip, KeysAreEasedSmoothly) {
  const MotionClip clip = parseMotionClip(
      R"({"keys": [{"dt": 0, "pose": {"right_elbow": 0}}, {"dt": 1, "pose": {"right_elbow": 90}}]})", "ease.json");
  EXPECT_DOUBLE_EQ(clip.poseAt(0)[PoseField::RightElbow], 0);
  EXPECT_DOUBLE_EQ(clip.poseAt(0.5)[PoseField::RightElbow], 45);
  EXPECT_DOUBLE_EQ(clip.poseAt(1)[PoseField::RightElbow], 90);
  EXPECT_LT(clip.poseAt(0.1)[PoseField::RightElbow], 9) << "slow start (smoothstep), not linear";
  EXPECT_EQ(clip.frameCount(), 31);
  EXPECT_DOUBLE_EQ(clip.poseAt(0)[PoseField::Z], standingPose()[PoseField::Z]) << "unset fields: standing pose";
}

TEST(Synthetic, RecordingKeepsTheGroundTruth) {
  test::TempDir dir("opensf-synth-rec");
  auto source = openSyntheticSource("synthetic:wave_right", smallParams());
  RecordingWriter writer(dir / "rec", {source->info().name, source->info().intrinsics, source->info().fps, nullptr});
  std::vector<Frame> written;
  for (std::int64_t i : {std::int64_t{0}, posedFrame(source->clip()), posedFrame(source->clip()) + 1}) {
    Frame f;
    source->render(i, f);
    writer.write(f);
    written.push_back(f);
  }
  writer.close();
  RecordingSource playback(dir / "rec");
  EXPECT_TRUE(playback.info().has_truth);
  ASSERT_EQ(playback.frameCount(), 3);
  for (const auto& original : written) {
    Frame f;
    ASSERT_TRUE(playback.read(f));
    EXPECT_EQ(cv::norm(f.depth, original.depth, cv::NORM_INF), 0.0);
    ASSERT_TRUE(f.truth.has_value());
    ASSERT_EQ(f.truth->joints.size(), original.truth->joints.size());
    for (std::size_t k = 0; k < f.truth->joints.size(); ++k) {
      const auto& a = f.truth->joints[k];
      const auto& b = original.truth->joints[k];
      EXPECT_EQ(a.name, b.name);
      EXPECT_LT((a.position - b.position).norm(), 1e-4f) << a.name;
      EXPECT_LT((a.pixel - b.pixel).norm(), 1e-2f) << a.name;
      EXPECT_EQ(a.visible, b.visible) << a.name;
    }
    ASSERT_FALSE(f.truth->person_mask.empty());
    EXPECT_EQ(cv::norm(f.truth->person_mask, original.truth->person_mask, cv::NORM_INF), 0.0);
  }
}

}  // namespace
}  // namespace opensf
