// Background models and segmentation on small hand-made frames with known
// answers, the bad inputs, and the full-scene ITOP frame without background.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/io/depth_png.h"
#include "core/segmentation/segmenter.h"
#include "core/synthetic/synthetic_source.h"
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

// The segmenter's erosion and median (one pass through rings of rows, only
// over the foreground's box) give cv::erode (a k x k rectangle) and then
// cv::medianBlur over the whole frame, bit for bit: random masks, boxes at the
// frame's edges, narrower than 16 pixels, one row high, every kernel size.
TEST(Segmentation, TheErosionAndMedianAreOpenCVsBitForBit) {
  cv::RNG rng(7);
  for (int trial = 0; trial < 120; ++trial) {
    const int ke = trial % 16;           // 0 and 1: no erosion
    const int km = 1 + 2 * (trial % 8);  // 1: no median
    SCOPED_TRACE(testing::Message() << "trial " << trial << ", erode " << ke << ", median " << km);
    // A box anywhere, edges included, 1 to 60 pixels each way, half of it set.
    const int bw = 1 + rng.uniform(0, 60), bh = trial % 10 == 0 ? 1 : 1 + rng.uniform(0, 60);
    const cv::Rect box(rng.uniform(-8, kW - bw + 8), rng.uniform(-8, kH - bh + 8), bw, bh);
    cv::Mat1w depth(kH, kW, std::uint16_t{0});
    const cv::Rect inside = box & cv::Rect(0, 0, kW, kH);
    for (int y = inside.y; y < inside.br().y; ++y)
      for (int x = inside.x; x < inside.br().x; ++x)
        if (rng.uniform(0, 4) > 0) depth(y, x) = 1500;
    Segmenter::Params p = params();
    p.segmentation.eroding_size = ke;
    p.segmentation.median_blur_size = km;
    Segmenter seg(p);
    UserSegment out;
    seg.process(cv::Mat1w(kH, kW, std::uint16_t{0}), kCamera, out);  // an empty background
    seg.process(depth, kCamera, out);

    cv::Mat1b expected = depth > 0;
    if (ke > 1) cv::erode(expected, expected, cv::getStructuringElement(cv::MORPH_RECT, {ke, ke}));
    if (km > 1) cv::medianBlur(expected, expected, km);
    EXPECT_EQ(cv::countNonZero(out.foreground != expected), 0);
  }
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

// A user cut in two by a band with no reading (the shadow between the legs
// walking side-on, or below forearms crossed over the belly), each piece tall
// enough for a person: still one user, both pieces in its mask. A piece as
// far behind as a second person would stand is someone else.
TEST(Segmentation, AUserCutInTwoStaysOneUser) {
  const auto person = [](std::uint16_t lower_mm) {
    cv::Mat1w d(kH, kW, std::uint16_t{3000});
    d(cv::Rect(60, 5, 30, 53)).setTo(1500);
    d(cv::Rect(60, 63, 30, 52)).setTo(lower_mm);
    return d;
  };
  for (const std::uint16_t lower_mm : {std::uint16_t{1500}, std::uint16_t{2200}}) {
    SCOPED_TRACE(lower_mm);
    Segmenter seg(params());
    UserSegment out;
    seg.process(cv::Mat1w(kH, kW, std::uint16_t{3000}), kCamera, out);
    cv::Mat1w whole = person(1500);
    whole(cv::Rect(60, 58, 30, 5)).setTo(1500);
    seg.process(whole, kCamera, out);
    ASSERT_EQ(out.users.size(), 1u);
    const int id = out.user_id;
    seg.process(person(lower_mm), kCamera, out);  // the band reads the wall: two pieces
    ASSERT_GE(out.contours.size(), 2u);
    EXPECT_EQ(out.user_id, id);
    EXPECT_EQ(out.user_mask(30, 75), 255);
    if (lower_mm == 1500) {
      EXPECT_EQ(out.users.size(), 1u);
      EXPECT_EQ(out.user_map(90, 75), id);
      EXPECT_EQ(out.user_mask(90, 75), 255);
      EXPECT_EQ(out.users[0].pixels, cv::countNonZero(out.user_mask));
      EXPECT_TRUE(out.users[0].box.contains({75, 12}) && out.users[0].box.contains({75, 108}));  // both pieces
    } else {
      EXPECT_EQ(out.users.size(), 2u);
      EXPECT_NE(out.user_map(90, 75), id);
      EXPECT_EQ(out.user_mask(90, 75), 0);
    }
  }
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

TEST(Segmentation, AReusedOutputHoldsOnlyThisFramesUser) {
  // The segmenter clears only where it wrote into the output last frame:
  // the person moving across the frame, through one output or a fresh one
  // each frame, and through a copy of the segmenter that did not write it.
  Segmenter seg(params());
  UserSegment reused;
  seg.process(cv::Mat1w(kH, kW, std::uint16_t{3000}), kCamera, reused);
  for (const int x : {10, 120, 60, 10}) {
    SCOPED_TRACE(x);
    Segmenter copy = seg;
    UserSegment fresh, through_copy = reused;  // through_copy shares reused's buffers
    seg.process(scene(x), kCamera, reused);
    copy.process(scene(x), kCamera, fresh);
    ASSERT_NE(reused.user_id, 0);
    EXPECT_EQ(cv::norm(reused.user_map, fresh.user_map, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(reused.user_mask, fresh.user_mask, cv::NORM_INF), 0);
    EXPECT_GT(cv::countNonZero(reused.user_mask), 25 * 55);  // (the erosion takes the edges)
    EXPECT_EQ(cv::countNonZero(reused.user_mask(reused.user_box)), cv::countNonZero(reused.user_mask));
    // The copy writes this frame's user into the buffers seg wrote last.
    Segmenter other = seg;
    seg.process(scene((x + 70) % 130), kCamera, reused);
    other.process(scene(x), kCamera, through_copy);
    EXPECT_EQ(cv::norm(through_copy.user_mask, fresh.user_mask, cv::NORM_INF), 0);
    seg.process(scene(x), kCamera, reused);
  }
  // Nobody: the mask is clear.
  seg.process(cv::Mat1w(kH, kW, std::uint16_t{3000}), kCamera, reused);
  EXPECT_EQ(reused.user_id, 0);
  EXPECT_EQ(cv::countNonZero(reused.user_mask), 0);
  EXPECT_EQ(cv::countNonZero(reused.user_map), 0);
  EXPECT_TRUE(reused.user_box.empty());
}

// A level camera 1.0 m above the floor looking at a wall 3.5 m away, a
// 0.3 x 1.7 m "person" standing on the floor 2.5 m away (kinectV1 160x120).
struct Room {
  cv::Mat1w depth;
  cv::Rect person;
};
Room handMadeRoom(bool with_person = true) {
  Room room{cv::Mat1w(kH, kW, std::uint16_t{3500}), {}};
  const auto& c = kCamera;
  for (int v = 0; v < kH; ++v) {
    const double ry = (v - c.cy) / c.fy;
    const double floor_z = ry > 0 ? 1.0 / ry : 1e9;  // where the ray meets the floor
    for (int u = 0; u < kW; ++u)
      if (floor_z < 3.5) room.depth(v, u) = static_cast<std::uint16_t>(std::lround(floor_z * 1000));
  }
  const double z = 2.5;
  const int u0 = static_cast<int>(std::lround(c.cx + c.fx * -0.15 / z)), u1 = static_cast<int>(std::lround(c.cx + c.fx * 0.15 / z));
  const int v0 = static_cast<int>(std::lround(c.cy + c.fy * (1.0 - 1.7) / z)), v1 = static_cast<int>(std::lround(c.cy + c.fy * 1.0 / z));
  room.person = cv::Rect(u0, v0, u1 - u0, v1 - v0);
  if (with_person) room.depth(room.person).setTo(2500);
  return room;
}

// Of `mask`'s pixels, the fraction inside `box`; of `box`, the fraction `mask` covers.
std::pair<double, double> insideAndCovered(const cv::Mat1b& mask, cv::Rect box) {
  const double total = cv::countNonZero(mask);
  const double inside = cv::countNonZero(mask(box & cv::Rect(0, 0, mask.cols, mask.rows)));
  return {total > 0 ? inside / total : 0.0, inside / box.area()};
}

TEST(Segmentation, NoBackgroundRemovesTheFloorAndFindsThePersonStandingOnIt) {
  // The feet touch the floor at the same depth: only the floor's removal
  // separates the person from it (and from the wall the floor runs into).
  const Room room = handMadeRoom();
  Segmenter seg(params("none"));
  UserSegment out;
  seg.process(room.depth, kCamera, out);
  ASSERT_TRUE(out.floor.found);
  EXPECT_NEAR(out.floor.d, 1.0, 0.03);                 // the camera's height
  EXPECT_GT(-out.floor.normal.y(), std::cos(3 * CV_PI / 180));  // up, within 3 degrees
  // No floor pixel left in the foreground: the rows below the feet are empty.
  const int below_feet = room.person.y + room.person.height + 2;
  EXPECT_EQ(cv::countNonZero(out.foreground.rowRange(below_feet, kH)), 0);
  ASSERT_NE(out.user_id, 0);
  const auto [inside, covered] = insideAndCovered(out.user_mask, room.person);
  EXPECT_GT(inside, 0.99);
  EXPECT_GT(covered, 0.8);  // less the ring the filters take and the feet within the floor clearance
}

TEST(Segmentation, NoBackgroundFloorOnlyWhenThereIsOne) {
  // A wall and a box, no floor: no plane facing up qualifies.
  Segmenter seg(params("none"));
  UserSegment out;
  seg.process(scene(60), kCamera, out);
  EXPECT_FALSE(out.floor.found);
}

TEST(Segmentation, NoBackgroundOnASyntheticFrameTracksThePerson) {
  // The synthetic room has a floor, a grazing side wall and a cabinet beside
  // the person: the tracked user must be the person, not those.
  SyntheticParams small;
  small.resolution = "320x240";
  auto source = openSyntheticSource("synthetic:still", small);
  Frame frame;
  source->render(source->clip().frameCount() * 3 / 5, frame);
  ASSERT_TRUE(frame.truth.has_value());
  Segmenter seg(params("none"));
  UserSegment out;
  seg.process(frame.depth, source->info().intrinsics, out);
  ASSERT_TRUE(out.floor.found);
  const cv::Mat1b& truth = frame.truth->person_mask;
  const double mask = cv::countNonZero(out.user_mask), person = cv::countNonZero(truth);
  const double both = cv::countNonZero(out.user_mask & truth);
  ASSERT_GT(mask, 0);
  EXPECT_GT(both / mask, 0.95);  // what is tracked is the person
  // and about as much of the person as background first gives (the empty room is frame 0)
  Frame empty;
  source->render(0, empty);
  Segmenter first(params("first"));
  UserSegment with_background;
  first.process(empty.depth, source->info().intrinsics, with_background);
  first.process(frame.depth, source->info().intrinsics, with_background);
  const double first_both = cv::countNonZero(with_background.user_mask & truth);
  EXPECT_GT(both, 0.85 * first_both) << "none " << both / person << " of the person, first " << first_both / person;
}

// A foot on the floor in front of handMadeRoom's person: a 0.2 m wide,
// 0.2 m long, 5 cm tall block from the person's front (2.5 m) toward the
// camera. Each pixel's depth is where its ray meets the block (its top, or
// its front face at 2.3 m). Returns the pixels it covers.
cv::Mat1b putFootOnTheFloor(Room& room) {
  const auto& c = kCamera;
  cv::Mat1b foot(kH, kW, std::uint8_t{0});
  constexpr double kHeight = 0.05, kFront = 2.3, kBack = 2.5, kHalfWidth = 0.1;
  for (int v = 0; v < kH; ++v) {
    const double ry = (v - c.cy) / c.fy;  // the ray's drop per metre of depth (the camera is 1 m up)
    if (ry <= 0) continue;
    double z = (1.0 - kHeight) / ry;      // on the top
    if (z < kFront) z = kFront;           // the front face, if the ray meets it below the top
    if (z > kBack || ry * z > 1.0) continue;
    for (int u = 0; u < kW; ++u) {
      const double x = (u - c.cx) / c.fx * z;
      if (std::abs(x) > kHalfWidth || room.depth(v, u) < z * 1000) continue;
      room.depth(v, u) = static_cast<std::uint16_t>(std::lround(z * 1000));
      foot(v, u) = 255;
    }
  }
  return foot;
}

TEST(Segmentation, TheGrowThresholdRecoversAFootOnTheFloor) {
  // Seen from 1 m up, all of a 5 cm foot lies within segmentation.threshold
  // (0.15 m) of the floor behind it: the threshold alone cuts it off. The
  // hysteresis brings back what is grow_threshold in front of the floor and
  // touches the person, and nothing of the floor around it.
  const Room empty = handMadeRoom(false);
  Room room = handMadeRoom();
  const cv::Mat1b foot = putFootOnTheFloor(room);
  ASSERT_GT(cv::countNonZero(foot), 40);
  const auto footPixelsInMask = [&](double grow) {
    Segmenter::Params p = params();
    p.segmentation.grow_threshold = grow;
    Segmenter seg(p);
    UserSegment out;
    seg.process(empty.depth, kCamera, out);
    seg.process(room.depth, kCamera, out);
    EXPECT_NE(out.user_id, 0);
    // Nothing beyond the person and the foot.
    cv::Mat1b either = foot.clone();
    either(room.person).setTo(255);
    EXPECT_EQ(cv::countNonZero(out.user_mask & ~either), 0) << "grow " << grow;
    return cv::countNonZero(out.user_mask & foot) / static_cast<double>(cv::countNonZero(foot));
  };
  EXPECT_LT(footPixelsInMask(0.0), 0.05);   // off: the threshold's cut
  EXPECT_GT(footPixelsInMask(0.03), 0.5);   // the part 3 cm or more in front of the floor
}

TEST(Segmentation, APartIsAttachedAfterAFrameWithTwoPeople) {
  // The attached part takes the tracked user's label. A frame with two
  // people leaves a second candidate behind in the segmenter's table; when
  // the next frame's user has that candidate's contour index (a part found
  // before it in scan order), the part must still get this frame's label,
  // not the stale one (which maps to nobody): synthetic:reach_forward lost
  // both arms reaching at the camera this way.
  Segmenter seg(params());
  UserSegment out;
  const cv::Mat1w wall(kH, kW, std::uint16_t{3000});
  seg.process(wall, kCamera, out);
  cv::Mat1w two = wall.clone();
  two(cv::Rect(20, 30, 30, 60)).setTo(1500);
  two(cv::Rect(100, 30, 30, 60)).setTo(1600);
  seg.process(two, kCamera, out);
  ASSERT_EQ(out.users.size(), 2u);
  cv::Mat1w one = wall.clone();
  one(cv::Rect(60, 30, 30, 60)).setTo(1500);  // the person, rows 30-89
  one.row(90).setTo(0);                        // a shadow's row
  one(cv::Rect(65, 91, 10, 9)).setTo(1500);    // below it: the part, listed first
  seg.process(one, kCamera, out);
  ASSERT_EQ(out.users.size(), 1u);
  EXPECT_EQ(out.users[0].contour, 1) << "the part's outline comes first (the case this test is about)";
  EXPECT_GT(cv::countNonZero(out.user_mask(cv::Rect(65, 92, 10, 7))), 30) << "the part is attached";
}

TEST(Segmentation, TheGrowThresholdAlsoGrowsFromAPartAttachedToTheUser) {
  // A foot cut off the leg by a row without readings (a shadow) is a part
  // attached to the user, and all of it is the user's (it reaches beyond the
  // user's box by more than the attaching gap); what the threshold cut off
  // the foot grows from it.
  const cv::Mat1w wall(kH, kW, std::uint16_t{3000});
  cv::Mat1w frame = wall.clone();
  frame(cv::Rect(60, 20, 30, 60)).setTo(1500);  // the person, rows 20-79
  frame.row(80).setTo(0);                         // the shadow's row
  frame(cv::Rect(65, 81, 10, 9)).setTo(2800);     // the foot's part: 0.2 m in front of the wall
  const cv::Rect cut(65, 90, 10, 6);              // within the growth's reach (2 x 4 px here) of the part
  frame(cut).setTo(2900);                         // 0.1 m in front: below the threshold
  const auto cutPixelsInMask = [&](double grow) {
    Segmenter::Params p = params();
    p.segmentation.grow_threshold = grow;
    Segmenter seg(p);
    UserSegment out;
    seg.process(wall, kCamera, out);
    seg.process(frame, kCamera, out);
    EXPECT_NE(out.user_id, 0);
    EXPECT_GT(cv::countNonZero(out.user_mask(cv::Rect(65, 82, 10, 7))), 30) << "the part is attached";
    return cv::countNonZero(out.user_mask(cut));
  };
  EXPECT_EQ(cutPixelsInMask(0.0), 0);
  EXPECT_EQ(cutPixelsInMask(0.03), cut.area());
}

TEST(Segmentation, NoBackgroundOnTheRealFullSceneTracksThePerson) {
  // ITOP: a person walking in a room, wall, floor and furniture in view. The
  // box is hand-checked on the depth image (head top row 72, the hands at
  // columns 110 and 182, the feet at the bottom). The mask is the person's
  // head, arms, torso and legs; a blob at 2.1 m in front of the legs
  // (columns 155..176, rows 150..197, 0.9 m nearer than the body) is attached
  // as a part cut off at a depth edge (it is most likely the raised leg).
  OPENSF_REQUIRE_REAL_DATA(dir, "itop");
  const cv::Mat1w depth = readDepthPng(dir / "itop-walk.png");
  const CameraIntrinsics camera{320, 240, 285.71, 285.71, 160, 120};
  Segmenter seg(params("none"));
  UserSegment out;
  seg.process(depth, camera, out);
  ASSERT_TRUE(out.floor.found);
  EXPECT_LT(out.floor.normal.y(), -0.9f);  // facing up (camera y is down), the camera pitched a little
  EXPECT_GT(out.floor.d, 0.8f);            // a camera at head height or so
  EXPECT_LT(out.floor.d, 2.0f);
  ASSERT_NE(out.user_id, 0);
  const cv::Rect person(105, 68, 82, 172);
  const auto [inside, covered] = insideAndCovered(out.user_mask, person);
  EXPECT_GT(inside, 0.98);
  EXPECT_GT(covered, 0.3);  // a walking silhouette fills about a third of its box
  const cv::Rect box = cv::boundingRect(out.user_mask);
  EXPECT_GT(box.height, person.height * 0.85);  // head to feet
  EXPECT_GT(box.width, person.width * 0.75);    // hand to hand
  for (const auto& p : out.points) ASSERT_TRUE(p.allFinite());
}

}  // namespace
}  // namespace opensf
