// The geodesic distance map on hand-made bodies with known distances.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/features/geodesic_map.h"
#include "core/io/depth_png.h"
#include "core/segmentation/segmenter.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

constexpr int kW = 160, kH = 120;
const CameraIntrinsics kCamera = CameraIntrinsics::kinectV1(kW, kH);

cv::Mat1w plus(std::uint16_t z = 2000) {
  cv::Mat1w d(kH, kW, std::uint16_t{0});
  d(cv::Rect(40, 55, 80, 10)).setTo(z);
  d(cv::Rect(75, 20, 10, 80)).setTo(z);
  return d;
}

GeodesicMap run(const cv::Mat1w& depth, GeodesicMapper::Params p = {}, cv::Point2f centroid = {-1, -1}) {
  p.geodesic.working_width = depth.cols;
  GeodesicMapper mapper(p);
  const cv::Mat1b mask = depth > 0;
  if (centroid.x < 0) {
    const cv::Moments m = cv::moments(mask, true);
    centroid = {static_cast<float>(m.m10 / m.m00), static_cast<float>(m.m01 / m.m00)};
  }
  GeodesicMap map;
  mapper.process(depth, mask, centroid, kCamera, map);
  return map;
}

TEST(Geodesic, PlusShapeDistancesAreArmLengths) {
  const GeodesicMap map = run(plus());
  ASSERT_TRUE(map.valid());
  EXPECT_EQ(map.island_pixels, 0);
  EXPECT_EQ(map.reached_pixels, map.body_pixels);
  // From the centre (80, 60) along a straight row: 40 px at 2 m.
  const double px = 2.0 / kCamera.fx;
  const float centre = map.distanceAt(map.source.x, 60);
  EXPECT_NEAR(map.distanceAt(40, 60) - centre, (map.source.x - 40) * px, 0.01);
  EXPECT_NEAR(map.distanceAt(119, 60) - centre, (119 - map.source.x) * px, 0.01);
  EXPECT_LT(map.distanceAt(0, 0), 0);  // off the body
  // The farthest pixels are at the arm ends.
  double best;
  cv::Point at;
  cv::minMaxLoc(map.distance(), nullptr, &best, nullptr, &at);
  EXPECT_TRUE(at.x <= 41 || at.x >= 118 || at.y <= 21 || at.y >= 98) << at;
  // The path from an arm end runs back to the source with falling distances.
  std::vector<cv::Point> path;
  map.pathToSource(40, 60, path);
  ASSERT_GT(path.size(), 30u);
  EXPECT_EQ(path.front(), cv::Point(40, 60));
  EXPECT_EQ(path.back(), map.source);
  for (std::size_t i = 1; i < path.size(); ++i)
    EXPECT_LT(map.distanceAt(path[i].x, path[i].y), map.distanceAt(path[i - 1].x, path[i - 1].y));
}

TEST(Geodesic, DepthStepCutsALimbOffAsAnIsland) {
  cv::Mat1w d = plus();
  d(cv::Rect(40, 55, 20, 10)).setTo(2300);  // the left arm's end is 0.3 m behind: a z step
  GeodesicMapper::Params p;
  p.geodesic.bridge_islands = false;
  const GeodesicMap map = run(d, p);
  EXPECT_EQ(map.island_pixels, 200);
  EXPECT_EQ(map.islands(60, 45), 255);
  EXPECT_LT(map.distanceAt(45, 60), 0);
  EXPECT_GE(map.distanceAt(70, 60), 0);
  // Bridged, the island gets distances (over the 0.3 m gap) and stays marked.
  const GeodesicMap bridged = run(d);
  EXPECT_EQ(bridged.island_pixels, 200);
  EXPECT_EQ(bridged.islands(60, 45), 255);
  EXPECT_GT(bridged.distanceAt(45, 60), bridged.distanceAt(60, 60) + 0.29f);
}

TEST(Geodesic, APersonAStepBehindIsNotBridged) {
  // The mask can hold a second person where the two overlap in the image
  // (synthetic:demo with synthetic.second_person): a part more than
  // kMaxBridgeBehind (0.4 m) behind the body stays an island, while one
  // 0.35 m behind, or 0.9 m in front (a foot kicked at the camera), bridges.
  cv::Mat1w d = plus();
  d(cv::Rect(40, 55, 20, 10)).setTo(2900);  // the arm's end 0.9 m behind: someone else
  const GeodesicMap map = run(d);
  EXPECT_EQ(map.island_pixels, 200);
  EXPECT_LT(map.distanceAt(45, 60), 0);
  EXPECT_GE(map.distanceAt(70, 60), 0);
  d(cv::Rect(40, 55, 20, 10)).setTo(2450);  // 0.45 m behind: past kMaxBridgeBehind
  EXPECT_LT(run(d).distanceAt(45, 60), 0);
  d(cv::Rect(40, 55, 20, 10)).setTo(2350);  // 0.35 m behind: within kMaxBridgeBehind, bridged
  EXPECT_GE(run(d).distanceAt(45, 60), 0);
  d(cv::Rect(40, 55, 20, 10)).setTo(1100);  // 0.9 m in front: bridged
  EXPECT_GE(run(d).distanceAt(45, 60), 0);
}

TEST(Geodesic, CentroidOffTheBodyStartsAtTheNearestBodyPixel) {
  // A ring: its centroid is in the hole (the 2012 code left the map empty).
  cv::Mat1w d(kH, kW, std::uint16_t{0});
  cv::circle(d, {80, 60}, 30, cv::Scalar(2000), 6);
  const GeodesicMap map = run(d, {}, {80, 60});
  ASSERT_TRUE(map.valid());
  EXPECT_NEAR(cv::norm(cv::Point2f(map.source) - cv::Point2f(80, 60)), 27, 3);
  EXPECT_EQ(map.reached_pixels, map.body_pixels);
}

TEST(Geodesic, TheSourceIsTheFirstOfTheNearestBodyPixels) {
  // A centroid halfway between body pixels: of the equally near ones, the
  // first in row order (the cells are looked at four at a time: a tie inside
  // a group of four, across two groups and across rows).
  cv::Mat1w d(kH, kW, std::uint16_t{0});
  d(cv::Rect(40, 50, 80, 20)).setTo(2000);
  EXPECT_EQ(run(d, {}, {80.5f, 60}).source, cv::Point(80, 60));
  EXPECT_EQ(run(d, {}, {79.5f, 60}).source, cv::Point(79, 60));
  EXPECT_EQ(run(d, {}, {81.5f, 59.5f}).source, cv::Point(81, 59));
  EXPECT_EQ(run(d, {}, {30.0f, 60}).source, cv::Point(40, 60));  // off the body: the nearest edge pixel
}

TEST(Geodesic, FourNeighboursAreLongerOnDiagonals) {
  cv::Mat1w d(kH, kW, std::uint16_t{0});
  d(cv::Rect(40, 20, 80, 80)).setTo(2000);
  GeodesicMapper::Params p4;
  p4.geodesic.neighbor_precision = 4;
  const GeodesicMap m8 = run(d), m4 = run(d, p4);
  EXPECT_GT(m4.distanceAt(41, 21), m8.distanceAt(41, 21) * 1.2f);  // Manhattan vs octile
  EXPECT_NEAR(m4.distanceAt(41, m4.source.y), m8.distanceAt(41, m8.source.y), 1e-4);
}

TEST(Geodesic, HeapAndBucketQueuesAgree) {
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  const cv::Mat1w depth = readDepthPng(dir / "depth-data-1070905432.png");
  const cv::Mat1b mask = depth > 0;
  const auto camera = CameraIntrinsics::kinectV1(640, 480);
  GeodesicMapper::Params heap, buckets;
  heap.queue = GeodesicQueue::BinaryHeap;
  buckets.queue = GeodesicQueue::Buckets;
  GeodesicMap a, b;
  GeodesicMapper(heap).process(depth, mask, {260, 290}, camera, a);
  GeodesicMapper(buckets).process(depth, mask, {260, 290}, camera, b);
  ASSERT_EQ(a.reached_pixels, b.reached_pixels);
  EXPECT_LT(cv::norm(a.distance(), b.distance(), cv::NORM_INF), 1e-4);
}

bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::equal(a.datastart, a.dataend, b.datastart);
}

// Two maps of one input, byte for byte (every grid, the padding included).
void expectSameMap(const GeodesicMap& expected, const GeodesicMap& map) {
  EXPECT_EQ(expected.source, map.source);
  EXPECT_EQ(expected.body_pixels, map.body_pixels);
  EXPECT_EQ(expected.reached_pixels, map.reached_pixels);
  EXPECT_EQ(expected.island_pixels, map.island_pixels);
  EXPECT_EQ(expected.max_distance, map.max_distance);
  EXPECT_TRUE(sameBytes(expected.distance_padded, map.distance_padded));
  EXPECT_TRUE(sameBytes(expected.predecessor_padded, map.predecessor_padded));
  EXPECT_TRUE(sameBytes(expected.points_padded, map.points_padded));
  EXPECT_TRUE(sameBytes(expected.islands, map.islands));
}

TEST(Geodesic, TheUsersBoxGivesTheWholeMasksMap) {
  // The pipeline passes the segmenter's user_box; the map must be the one
  // the whole mask gives, byte for byte.
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  const auto camera = CameraIntrinsics::kinectV1(640, 480);
  int with_user = 0;
  for (const char* name : {"depth-data-1028894671.png", "depth-data-1045879925.png", "depth-data-1058893191.png",
                           "depth-data-1070905432.png", "depth-data-1166565565.png", "depth-data-1399145206.png"}) {
    SCOPED_TRACE(name);
    const cv::Mat1w depth = readDepthPng(dir / name);
    UserSegment segment;
    Segmenter segmenter = test::segmenterWithEmptyBackground(camera, segment);
    segmenter.process(depth, camera, segment);
    with_user += segment.user_id != 0;
    GeodesicMapper mapper;
    GeodesicMap whole, boxed;
    mapper.process(depth, segment.user_mask, segment.centroid, camera, whole);
    mapper.process(depth, segment.user_mask, segment.user_box, segment.centroid, camera, boxed);
    EXPECT_EQ(cv::countNonZero(segment.user_mask(segment.user_box)), cv::countNonZero(segment.user_mask));
    expectSameMap(whole, boxed);
  }
  EXPECT_GE(with_user, 5);
}

TEST(Geodesic, AReusedOutputGivesAFreshOnesMap) {
  // The mapper clears only the cells it wrote into the output last frame:
  // users of other boxes one after the other (and nobody) through one output
  // must give the grids a fresh output gets, byte for byte; so must a copy of
  // the mapper (it did not write the output) and another output in between.
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  const auto camera = CameraIntrinsics::kinectV1(640, 480);
  UserSegment segment;
  Segmenter segmenter = test::segmenterWithEmptyBackground(camera, segment);
  GeodesicMapper mapper;
  GeodesicMap reused, other;
  int compared = 0;
  for (const char* name : {"depth-data-1070905432.png", "depth-data-1399145206.png", "depth-data-1028894671.png",
                           "depth-data-1166565565.png", "", "depth-data-1045879925.png", "depth-data-1058893191.png"}) {
    SCOPED_TRACE(name);
    const cv::Mat1w depth = *name ? readDepthPng(dir / name) : cv::Mat1w(480, 640, std::uint16_t{0});
    segmenter.process(depth, camera, segment);
    GeodesicMap fresh;
    GeodesicMapper(mapper.params()).process(depth, segment.user_mask, segment.user_box, segment.centroid, camera, fresh);
    const auto expectFresh = [&](const GeodesicMap& map) { expectSameMap(fresh, map); };
    mapper.process(depth, segment.user_mask, segment.user_box, segment.centroid, camera, reused);
    expectFresh(reused);
    if (++compared % 3 == 0) {
      GeodesicMapper copy = mapper;  // it did not write reused's buffers
      copy.process(depth, segment.user_mask, segment.user_box, segment.centroid, camera, reused);
      expectFresh(reused);
      mapper.process(depth, segment.user_mask, segment.user_box, segment.centroid, camera, other);
      expectFresh(other);
    }
  }
}

// Without the real frames too: hand-made bodies in other boxes one after the
// other (a plus, the plus moved with a block cut off as an island, nobody),
// through one output, and into outputs this mapper never wrote whose bytes
// are garbage (a new buffer's are whatever malloc left): every cell off this
// frame's body and the padding must come out cleared, the same bytes whatever
// the garbage and the same as the reused output's.
TEST(Geodesic, AnOutputItDidNotWriteIsClearedOffTheBody) {
  GeodesicMapper::Params p;
  p.geodesic.working_width = kW;
  GeodesicMapper mapper(p);
  GeodesicMap reused;
  cv::Mat1w moved(kH, kW, std::uint16_t{0});
  plus()(cv::Rect(30, 10, 100, 100)).copyTo(moved(cv::Rect(10, 15, 100, 100)));
  moved(cv::Rect(120, 20, 20, 20)).setTo(2300);  // 0.3 m behind: an island, bridged
  const cv::Mat1w frames[] = {plus(), moved, cv::Mat1w(kH, kW, std::uint16_t{0}), plus(2500), moved};
  for (const cv::Mat1w& depth : frames) {
    const cv::Mat1b mask = depth > 0;
    const cv::Rect box = cv::boundingRect(mask);
    const cv::Point2f centroid = box.empty() ? cv::Point2f(-1, -1) : cv::Point2f(70, 60);
    mapper.process(depth, mask, box, centroid, kCamera, reused);
    for (const int garbage : {0x55, 0xAA}) {
      SCOPED_TRACE(garbage);
      GeodesicMap poisoned;
      poisoned.distance_padded.create(kH + 2, kW + 2);
      poisoned.predecessor_padded.create(kH + 2, kW + 2);
      poisoned.points_padded.create(kH + 2, kW + 2);
      poisoned.islands.create(kH, kW);
      for (cv::Mat* m : std::initializer_list<cv::Mat*>{&poisoned.distance_padded, &poisoned.predecessor_padded,
                                                        &poisoned.points_padded, &poisoned.islands})
        std::memset(m->data, garbage, m->total() * m->elemSize());
      GeodesicMapper(mapper.params()).process(depth, mask, box, centroid, kCamera, poisoned);
      expectSameMap(reused, poisoned);
    }
  }
  EXPECT_GT(reused.island_pixels, 0);  // the last frame's block
  EXPECT_GE(reused.distanceAt(130, 30), 0);  // bridged: its distances and predecessors were compared too
}

TEST(Geodesic, EmptyInputsGiveAnEmptyMap) {
  GeodesicMapper mapper;
  GeodesicMap map;
  mapper.process(cv::Mat1w(), cv::Mat1b(), {0, 0}, kCamera, map);
  EXPECT_FALSE(map.valid());
  mapper.process(cv::Mat1w(kH, kW, std::uint16_t{0}), cv::Mat1b(kH, kW, std::uint8_t{0}), {80, 60}, kCamera, map);
  EXPECT_FALSE(map.valid());
  EXPECT_EQ(map.body_pixels, 0);
  // A mask over pixels without depth is no body either.
  mapper.process(cv::Mat1w(kH, kW, std::uint16_t{0}), cv::Mat1b(kH, kW, std::uint8_t{255}), {80, 60}, kCamera, map);
  EXPECT_FALSE(map.valid());
  std::vector<cv::Point> path;
  map.pathToSource(3, 3, path);
  EXPECT_TRUE(path.empty());
}

}  // namespace
}  // namespace opensf
