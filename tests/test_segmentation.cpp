// Background models and segmentation on small hand-made frames with known
// answers, the bad inputs, and the full-scene ITOP frame without background.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/io/depth_png.h"
#include "core/segmentation/segmenter.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

constexpr int kW = 160, kH = 120;
const CameraIntrinsics kCamera = CameraIntrinsics::kinectV1(kW, kH);

Segmenter::Params params(const std::string& method = "first") {
  Segmenter::Params p;
  p.background.method = method;
  return p;
}

// A standing "person": a 30 x 60 px box at 1.5 m (0.3 x 0.6 m), in front of a wall.
cv::Mat1w scene(int x, std::uint16_t wall = 3000) { return test::boxDepth(kW, kH, wall, {x, 30, 30, 60}, 1500); }

TEST(Segmentation, FirstFrameIsTheBackground) {
  Segmenter seg(params());
  UserSegment out;
  seg.process(scene(-100), kCamera, out);  // the empty room
  EXPECT_EQ(out.user_id, 0);
  EXPECT_TRUE(out.users.empty());
  seg.process(scene(60), kCamera, out);
  ASSERT_EQ(out.users.size(), 1u);
  EXPECT_EQ(out.user_id, out.users[0].id);
  // The filled contour of the eroded + median-filtered box: the box, give or take the border.
  EXPECT_NEAR(out.user_pixels, 30 * 60, 30 * 4 + 60 * 4);
  EXPECT_NEAR(out.centroid.x, 74.5, 1.0);
  EXPECT_NEAR(out.centroid.y, 59.5, 1.0);
  EXPECT_EQ(cv::countNonZero(out.user_mask), out.user_pixels);
  EXPECT_EQ(out.points.size(), static_cast<std::size_t>(out.user_pixels));
  for (const auto& p : out.points) EXPECT_NEAR(p.z(), 1.5f, 1e-6f);
  EXPECT_EQ(seg.background().at<std::uint16_t>(0, 0), 3000);
}

TEST(Segmentation, EmptyBackgroundMasksNothing) {
  // A background-removed first frame (all zeros): every valid pixel is foreground.
  Segmenter seg(params());
  UserSegment out;
  seg.process(cv::Mat1w(kH, kW, std::uint16_t{0}), kCamera, out);
  seg.process(test::boxDepth(kW, kH, 0, {60, 30, 30, 60}, 1500), kCamera, out);
  EXPECT_GT(out.user_pixels, 1500);
}

TEST(Segmentation, FirstFrameWithThePersonFindsNobodyAndDoesNotBreak) {
  Segmenter seg(params());
  UserSegment out;
  seg.process(scene(60), kCamera, out);
  EXPECT_EQ(out.user_pixels, 0);
  seg.process(scene(60), kCamera, out);
  EXPECT_EQ(out.user_pixels, 0);  // the person is part of the background: the manual's BackgroundFirst
  seg.process(scene(110), kCamera, out);  // steps aside: the new place is foreground
  EXPECT_GT(out.user_pixels, 1000);
}

TEST(Segmentation, BadInputsReportNothing) {
  for (const std::string method : {"first", "median", "running", "none"}) {
    SCOPED_TRACE(method);
    Segmenter seg(params(method));
    UserSegment out;
    seg.process(cv::Mat1w(), kCamera, out);
    EXPECT_EQ(out.user_id, 0);
    seg.process(cv::Mat1w(kH, kW, std::uint16_t{0}), kCamera, out);
    EXPECT_EQ(out.user_pixels, 0);
    seg.process(cv::Mat1w(kH, kW, std::uint16_t{2000}), kCamera, out);  // a flat wall
    seg.process(cv::Mat1w(kH / 2, kW / 2, std::uint16_t{0}), kCamera, out);  // another size
    EXPECT_EQ(out.user_map.size(), cv::Size(kW / 2, kH / 2));
    // Holes everywhere: a person-shaped speckle.
    cv::Mat1w holes = test::boxDepth(kW, kH, 0, {60, 30, 30, 60}, 1500);
    for (int y = 0; y < kH; y += 3)
      for (int x = y % 2; x < kW; x += 2) holes(y, x) = 0;
    seg.process(holes, kCamera, out);
    for (const auto& p : out.points) EXPECT_TRUE(p.allFinite());
  }
}

TEST(Segmentation, PersonTouchingTheBorder) {
  Segmenter seg(params());
  UserSegment out;
  seg.process(cv::Mat1w(kH, kW, std::uint16_t{3000}), kCamera, out);
  seg.process(test::boxDepth(kW, kH, 3000, {0, 30, 30, 90}, 1500), kCamera, out);
  ASSERT_EQ(out.users.size(), 1u);
  EXPECT_GT(out.user_pixels, 2000);
  EXPECT_EQ(out.user_mask(60, 0), 255);
}

TEST(Segmentation, SeveralPeopleKeepTheirIds) {
  Segmenter seg(params());
  UserSegment out;
  seg.process(cv::Mat1w(kH, kW, std::uint16_t{3000}), kCamera, out);
  auto two = [](int a, int b, int wide) {
    cv::Mat1w d(kH, kW, std::uint16_t{3000});
    d(cv::Rect(a, 30, wide, 60)).setTo(1500);
    d(cv::Rect(b, 30, 30, 60)).setTo(1600);
    return d;
  };
  seg.process(two(20, 100, 34), kCamera, out);
  ASSERT_EQ(out.users.size(), 2u);
  const int big = out.users[0].id, small = out.users[1].id;
  EXPECT_NE(big, small);
  EXPECT_EQ(out.user_id, big);  // largest by default
  EXPECT_EQ(out.user_map(60, 30), big);
  EXPECT_EQ(out.user_map(60, 110), small);
  // They move a little, and the smaller one becomes the larger one: ids follow the pixels.
  seg.process(two(24, 96, 26), kCamera, out);
  ASSERT_EQ(out.users.size(), 2u);
  EXPECT_EQ(out.user_map(60, 30), big);
  EXPECT_EQ(out.user_map(60, 110), small);
  EXPECT_EQ(out.user_id, small);

  // segmentation.user picks one by id.
  Segmenter::Params p = params();
  p.segmentation.user = big;
  seg.setParams(p);
  seg.process(two(24, 96, 26), kCamera, out);
  EXPECT_EQ(out.user_id, big);
  EXPECT_EQ(out.user_mask(60, 30), 255);
  EXPECT_EQ(out.user_mask(60, 110), 0);
  p.segmentation.user = 200;  // nobody has it
  seg.setParams(p);
  seg.process(two(24, 96, 26), kCamera, out);
  EXPECT_EQ(out.user_id, 0);
  EXPECT_EQ(cv::countNonZero(out.user_mask), 0);
}

TEST(Segmentation, MedianBackgroundIgnoresAPassingObject) {
  Segmenter::Params p = params("median");
  p.background.median_frames = 3;
  Segmenter seg(p);
  UserSegment out;
  seg.process(cv::Mat1w(kH, kW, std::uint16_t{3000}), kCamera, out);
  seg.process(scene(60), kCamera, out);  // someone walks through while learning
  seg.process(cv::Mat1w(kH, kW, std::uint16_t{3000}), kCamera, out);
  EXPECT_EQ(seg.background()(60, 70), 3000);
  seg.process(scene(60), kCamera, out);
  EXPECT_GT(out.user_pixels, 1000);
}

TEST(Segmentation, RunningBackgroundLearnsAroundTheUser) {
  Segmenter::Params p = params("running");
  p.background.learning_rate = 0.5;
  Segmenter seg(p);
  UserSegment out;
  seg.process(cv::Mat1w(kH, kW, std::uint16_t{3000}), kCamera, out);
  for (int i = 0; i < 6; ++i) seg.process(scene(60, 2900), kCamera, out);  // the wall drifts (less than the threshold)
  EXPECT_NEAR(seg.background()(5, 5), 2900, 10);
  EXPECT_EQ(seg.background()(60, 70), 3000);  // behind the user: not learned
  EXPECT_GT(out.user_pixels, 1000);
}

TEST(Segmentation, UnknownMethodIsAnError) {
  Segmenter seg;
  EXPECT_THROW(seg.setParams(params("magic")), Error);
}

TEST(Segmentation, SaveRestoreGivesTheSameFrame) {
  Segmenter seg(params());
  UserSegment a, b;
  seg.process(cv::Mat1w(kH, kW, std::uint16_t{3000}), kCamera, a);
  seg.process(scene(40), kCamera, a);
  const SegmenterState state = seg.saveState();
  seg.process(scene(50), kCamera, a);
  seg.process(scene(90), kCamera, b);  // moves the state on
  seg.restoreState(state);
  seg.process(scene(50), kCamera, b);
  EXPECT_EQ(a.user_id, b.user_id);
  EXPECT_EQ(cv::norm(a.user_map, b.user_map, cv::NORM_INF), 0);
}

TEST(Segmentation, NoBackgroundOnAFullSceneDoesNotBreak) {
  // KNOWN LIMITATION: on this frame the floor fit does not find the floor
  // (the constrained RANSAC either rejects every plane or picks a wall
  // corner), so the walking person stays joined to the floor and is not the
  // tracked user. This test only holds what is true today: no crash, finite
  // output, components found. The person region (x 100..190, y 60..235,
  // hand-checked) is what a working floor removal must give.
  OPENSF_REQUIRE_REAL_DATA(dir, "itop");
  const cv::Mat1w depth = readDepthPng(dir / "itop-walk.png");
  const CameraIntrinsics camera{320, 240, 285.71, 285.71, 160, 120};
  Segmenter seg(params("none"));
  UserSegment out;
  seg.process(depth, camera, out);
  EXPECT_GT(out.contours.size(), 1u);
  for (const auto& p : out.points) ASSERT_TRUE(p.allFinite());
  if (out.floor.found) {
    EXPECT_TRUE(out.floor.normal.allFinite());
  }
}

}  // namespace
}  // namespace opensf
