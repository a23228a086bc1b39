// Iso-patches and feature points: hand-made bodies with known extrema, and
// the real Kinect frames with hand-checked head and hand regions.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/features/feature_detector.h"
#include "core/features/geodesic_map.h"
#include "core/io/depth_png.h"
#include "core/params/param_table.h"
#include "core/eval/feature_scoring.h"
#include "core/pipeline/pipeline.h"
#include "core/segmentation/segmenter.h"
#include "core/sources/source_factory.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

// A plus-shaped body at 2 m: arms and legs 30 px long, 10 px thick.
cv::Mat1w plusBody(int w = 160, int h = 120) {
  cv::Mat1w depth(h, w, std::uint16_t{0});
  depth(cv::Rect(w / 2 - 40, h / 2 - 5, 80, 10)).setTo(2000);
  depth(cv::Rect(w / 2 - 5, h / 2 - 40, 10, 80)).setTo(2000);
  return depth;
}

struct Detected {
  GeodesicMap map;
  FeatureSet features;
};

Detected detect(const cv::Mat1w& depth, const CameraIntrinsics& camera, GeodesicParams gp = {},
                FeatureParams fp = {}) {
  Detected d;
  gp.working_width = depth.cols;
  GeodesicMapper mapper({gp});
  cv::Mat1b mask = depth > 0;
  const cv::Moments m = cv::moments(mask, true);
  mapper.process(depth, mask, {static_cast<float>(m.m10 / m.m00), static_cast<float>(m.m01 / m.m00)}, camera, d.map);
  FeatureDetector detector(fp);
  detector.process(d.map, d.features);
  return d;
}

TEST(Features, PlusShapeHasItsFourArmEnds) {
  const cv::Mat1w depth = plusBody();
  const auto camera = CameraIntrinsics::kinectV1(160, 120);
  FeatureParams fp;
  fp.iso_patch_width = 0.05;  // the arms are ~0.4 m long at this scale
  const Detected d = detect(depth, camera, {}, fp);
  ASSERT_TRUE(d.features.has_torso);
  ASSERT_EQ(d.features.points.size(), 4u);
  const cv::Point2f ends[] = {{40, 60}, {119, 60}, {80, 20}, {80, 99}};
  for (const auto& end : ends) {
    bool found = false;
    for (const auto& f : d.features.points) found |= cv::norm(f.pixel - end) < 6;
    EXPECT_TRUE(found) << "no feature near the arm end " << end;
  }
  for (const auto& f : d.features.points) {
    // The path runs from the feature to the centre.
    ASSERT_GT(f.path_length, 1);
    EXPECT_EQ(d.features.paths[static_cast<std::size_t>(f.path_begin)], f.working);
    EXPECT_EQ(d.features.paths[static_cast<std::size_t>(f.path_begin + f.path_length - 1)], d.map.source);
    EXPECT_GT(f.geodesic, 0.25f);
  }
}

TEST(Features, EmptyMapGivesNothing) {
  GeodesicMap map;
  FeatureSet features;
  FeatureDetector detector;
  detector.process(map, features);
  EXPECT_FALSE(features.has_torso);
  EXPECT_TRUE(features.points.empty());
}

TEST(Features, NearbyLowerFeatureIsSuppressed) {
  // Two prongs of nearly the same length 6 px apart at the end of one arm:
  // the shorter one is within 0.2 m (3D and geodesic) of the longer one.
  cv::Mat1w depth(120, 160, std::uint16_t{0});
  depth(cv::Rect(60, 55, 50, 10)).setTo(2000);   // arm to the right
  depth(cv::Rect(108, 50, 8, 3)).setTo(2000);    // prong up-right, longer
  depth(cv::Rect(108, 66, 6, 3)).setTo(2000);
  depth(cv::Rect(60, 40, 10, 40)).setTo(2000);   // body
  const Detected d = detect(depth, CameraIntrinsics::kinectV1(160, 120));
  for (std::size_t i = 0; i < d.features.points.size(); ++i)
    for (std::size_t j = 0; j < d.features.points.size(); ++j) {
      if (i == j) continue;
      const auto& a = d.features.points[i];
      const auto& b = d.features.points[j];
      const bool close = (a.position - b.position).norm() < 0.2f && std::abs(a.geodesic - b.geodesic) < 0.2f;
      EXPECT_FALSE(close && b.geodesic > a.geodesic) << "feature " << i << " should have been suppressed";
    }
}

// A slab of a body at 2.5 m with a forearm lying across its chest, 15 cm in
// front of it (the graph joins it to the chest across the step): its end is
// no geodesic extremum, but it is a protrusion's tip.
cv::Mat1w slabWithForearm(cv::Rect& forearm) {
  cv::Mat1w depth(120, 160, std::uint16_t{0});
  depth(cv::Rect(55, 8, 50, 104)).setTo(2500);  // the body, 0.85 x 1.8 m
  forearm = cv::Rect(62, 30, 30, 8);              // 0.5 x 0.14 m, 0.4-0.5 m above the centre
  depth(forearm).setTo(2410);  // 9 cm: within geodesic.max_z_dist, the graph takes the short cut
  return depth;
}

bool featureNear(const FeatureSet& features, cv::Point2f pixel, float radius_px) {
  return std::any_of(features.points.begin(), features.points.end(),
                     [&](const FeaturePoint& f) { return cv::norm(f.pixel - pixel) < radius_px; });
}

TEST(Features, AForearmOnTheChestIsAProtrusionTip) {
  cv::Rect forearm;
  const cv::Mat1w depth = slabWithForearm(forearm);
  const auto camera = CameraIntrinsics::kinectV1(160, 120);
  FeatureParams on, off;  // off: the extrema alone, whatever the default
  on.protrusions = true;
  off.protrusions = false;
  const Detected without = detect(depth, camera, {}, off);
  const Detected with = detect(depth, camera, {}, on);
  // The forearm's far end (from the bridge) is on one of its short sides.
  const cv::Point2f left(static_cast<float>(forearm.x), static_cast<float>(forearm.y + forearm.height / 2));
  const cv::Point2f right(static_cast<float>(forearm.br().x - 1), left.y);
  EXPECT_FALSE(featureNear(without.features, left, 6) || featureNear(without.features, right, 6))
      << "the extrema alone find the forearm (this test is then about nothing)";
  ASSERT_TRUE(featureNear(with.features, left, 6) || featureNear(with.features, right, 6));
  int protrusion_points = 0;
  for (const auto& f : with.features.points) {
    if (f.source != FeatureSource::Protrusion) continue;
    ++protrusion_points;
    EXPECT_TRUE(forearm.contains(cv::Point(f.pixel))) << "a protrusion point off the forearm at " << f.pixel;
    EXPECT_GE(f.geodesic, 0.3f);
    ASSERT_GT(f.path_length, 1);
    EXPECT_EQ(with.features.paths[static_cast<std::size_t>(f.path_begin)], f.working);
  }
  EXPECT_GE(protrusion_points, 1);
  EXPECT_LE(protrusion_points, 2);  // its two ends at most
  // The extrema are the same with or without (a protrusion point is added, never replaces).
  for (const auto& f : without.features.points) EXPECT_TRUE(featureNear(with.features, f.pixel, 0.5f));
}

TEST(Features, AFlatBodyHasNoProtrusions) {
  // The same slab without the forearm, and the plus-shaped body: nothing in
  // front of anything, so no protrusion point.
  cv::Rect forearm;
  cv::Mat1w slab = slabWithForearm(forearm);
  slab(forearm).setTo(2500);
  FeatureParams on;
  on.protrusions = true;
  for (const cv::Mat1w& depth : {slab, plusBody()}) {
    const Detected d = detect(depth, CameraIntrinsics::kinectV1(160, 120), {}, on);
    for (const auto& f : d.features.points) EXPECT_EQ(f.source, FeatureSource::Extremum) << f.pixel;
  }
}

// synthetic:cross_arms holds the forearms crossed on the chest from about
// frame 120 to 185: without protrusions the hands had a feature within 10 cm
// in 38% of the frames after the entrance; both hands need one in most.
TEST(Features, CrossedArmsHandsGetAFeature) {
  ParamSet params;
  params.features.protrusions = true;
  FeatureScorer scorer;
  test::runPipeline("synthetic:cross_arms", params, [&](const FrameResult& r) {
    if (r.index >= 130) scorer.add(r.index, r.features, r.tracks, *r.truth);
    return r.index < 185;
  });
  const FeatureEvalSummary e = scorer.summary();
  for (const auto& s : e.extremities) {
    if (s.name != "left_hand_tip" && s.name != "right_hand_tip") continue;
    SCOPED_TRACE(s.name);
    EXPECT_GT(s.visible, 50);
    EXPECT_GT(s.withinRate(), 0.8);
  }
}

// ---- Real frames ---------------------------------------------------------

// Hand-checked regions (640x480 pixels), from looking at each frame rendered
// with its features: the head and both hands of the front person.
struct FrameTruth {
  const char* file;
  cv::Rect head, left_hand, right_hand;  // "left/right" as seen in the image
};

const FrameTruth kSkeltrack[] = {
    {"depth-data-1028894671.png", {255, 90, 100, 100}, {60, 320, 90, 90}, {455, 295, 95, 85}},    // arms out
    {"depth-data-1045879925.png", {280, 90, 100, 110}, {60, 70, 90, 90}, {480, 60, 90, 90}},      // fists up
    {"depth-data-1058893191.png", {265, 90, 100, 100}, {80, 180, 90, 90}, {430, 160, 90, 90}},    // fists up, lower
    {"depth-data-1070905432.png", {270, 100, 100, 100}, {0, 20, 80, 80}, {395, 290, 95, 80}},     // hand in front
    {"depth-data-1166565565.png", {270, 40, 110, 110}, {70, 370, 100, 70}, {410, 0, 100, 100}},   // one arm high
};
// depth-data-1399145206.png shows two people: not a single-person frame.

void render(const cv::Mat1w& depth, const FrameResult& r, const FrameTruth& truth, const std::filesystem::path& path) {
  cv::Mat1b gray;
  depth.convertTo(gray, CV_8U, 255.0 / 4000.0);
  cv::Mat3b image;
  cv::cvtColor(gray, image, cv::COLOR_GRAY2BGR);
  for (int y = 0; y < image.rows; y += 20) cv::line(image, {0, y}, {y % 100 == 0 ? 12 : 5, y}, {0, 255, 255});
  for (int x = 0; x < image.cols; x += 20) cv::line(image, {x, 0}, {x, x % 100 == 0 ? 12 : 5}, {0, 255, 255});
  for (const auto& f : r.features.points) {
    for (int k = 0; k < f.path_length; ++k) {
      const cv::Point p = r.features.paths[static_cast<std::size_t>(f.path_begin + k)] * r.geodesic.step;
      image(p) = {255, 0, 255};
    }
    cv::circle(image, f.pixel, 6, {0, 0, 255}, 2);
    cv::putText(image, cv::format("%d,%d", int(f.pixel.x), int(f.pixel.y)), f.pixel + cv::Point2f(8, 0), 0, 0.4,
                {0, 255, 0});
  }
  for (int y = 0; y < r.geodesic.height; ++y)
    for (int x = 0; x < r.geodesic.width; ++x)
      if (r.geodesic.islands(y, x)) image(y * r.geodesic.step, x * r.geodesic.step) = {0, 0, 200};
  cv::circle(image, r.features.torso_pixel, 5, {255, 0, 0}, cv::FILLED);
  for (const cv::Rect& box : {truth.head, truth.left_hand, truth.right_hand}) cv::rectangle(image, box, {0, 200, 0});
  cv::imwrite(path.string(), image);
}

// The detector's output on a map's cells (boxed) is the whole grid's, byte for byte.
void expectSameFeatures(const FeatureSet& whole, const FeatureSet& boxed) {
  ASSERT_EQ(boxed.patches.size(), whole.patches.size());
  EXPECT_EQ(cv::countNonZero(boxed.patches != whole.patches), 0);
  EXPECT_EQ(boxed.patch_count, whole.patch_count);
  EXPECT_EQ(boxed.tip_patches, whole.tip_patches);
  ASSERT_EQ(boxed.points.size(), whole.points.size());
  for (std::size_t k = 0; k < whole.points.size(); ++k) {
    EXPECT_EQ(boxed.points[k].working, whole.points[k].working);
    EXPECT_EQ(boxed.points[k].geodesic, whole.points[k].geodesic);
  }
  EXPECT_EQ(boxed.paths, whole.paths);
}

TEST(Features, TheMapsBodyCellsGiveTheWholeGridsPatchesAndFeatures) {
  // The detector smooths, bands and scans only the map's cells that may be
  // on the body (GeodesicMap::cells, plus a margin): the patches and the
  // features must be those of the whole grid (cells not known), byte for byte.
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  const auto camera = CameraIntrinsics::kinectV1(640, 480);
  UserSegment segment;
  Segmenter segmenter = test::segmenterWithEmptyBackground(camera, segment);
  GeodesicMapper mapper;
  FeatureDetector boxed_detector, whole_detector;
  GeodesicMap map;
  FeatureSet boxed, whole;
  int compared = 0;
  for (const FrameTruth& truth : kSkeltrack) {
    SCOPED_TRACE(truth.file);
    const cv::Mat1w depth = readDepthPng(dir / truth.file);
    segmenter.process(depth, camera, segment);
    mapper.process(depth, segment.user_mask, segment.user_box, segment.centroid, camera, map);
    if (!map.valid()) continue;
    ASSERT_FALSE(map.cells.empty());
    EXPECT_LT(map.cells.area(), map.width * map.height);  // a box, not the grid
    boxed_detector.process(map, boxed);
    map.cells = {};
    whole_detector.process(map, whole);
    ++compared;
    expectSameFeatures(whole, boxed);
  }
  EXPECT_GE(compared, 5);
}

// Without the real frames: users at the image's edges. The map's cells stop
// at the grid's edge however far the box reaches (the mapper is told a box
// past the image's edges once), they hold every body cell, and the detector's
// one-cell margin round them, clipped to the grid, gives the whole grid's
// patches and features; with the border margin 0 the features at the edge
// count too.
TEST(Features, ABoxAtTheImagesEdgeKeepsItsCellsInTheGridAndGivesTheWholeGridsFeatures) {
  struct Case {
    const char* name;
    cv::Size image;
    std::vector<cv::Rect> body;  // 2 m deep
    cv::Rect told_box;           // empty: the mask's bounding box
    cv::Rect cells;              // expected (working cells)
  };
  const Case cases[] = {
      {"left and top", {160, 120}, {{0, 30, 70, 10}, {25, 0, 10, 75}}, {}, {0, 0, 70, 75}},
      {"right and bottom", {160, 120}, {{90, 80, 70, 10}, {125, 45, 10, 75}}, {}, {90, 45, 70, 75}},
      {"edge to edge", {160, 120}, {{0, 55, 160, 10}, {75, 0, 10, 120}}, {}, {0, 0, 160, 120}},
      {"a box past the left and top", {160, 120}, {{0, 30, 70, 10}, {25, 0, 10, 75}}, {-8, -8, 78, 83}, {0, 0, 70, 75}},
      // Working step 2 on 322 columns: 161 cells, the last one pixel 320's.
      {"right and bottom, every other pixel", {322, 240}, {{180, 160, 142, 20}, {250, 90, 20, 150}}, {},
       {90, 45, 71, 75}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    cv::Mat1w depth(c.image, std::uint16_t{0});
    for (const cv::Rect& part : c.body) depth(part).setTo(2000);
    const cv::Mat1b mask = depth > 0;
    const cv::Rect box = c.told_box.empty() ? cv::boundingRect(mask) : c.told_box;
    const cv::Moments m = cv::moments(mask, true);
    const cv::Point2f centroid(static_cast<float>(m.m10 / m.m00), static_cast<float>(m.m01 / m.m00));
    const auto camera = CameraIntrinsics::kinectV1(c.image.width, c.image.height);
    GeodesicMap map;
    GeodesicMapper().process(depth, mask, box, centroid, camera, map);  // working width 160
    ASSERT_TRUE(map.valid());
    EXPECT_EQ(map.cells, c.cells);
    EXPECT_EQ(map.cells & cv::Rect(0, 0, map.width, map.height), map.cells);
    for (int y = 0; y < map.height; ++y)
      for (int x = 0; x < map.width; ++x)
        if (mask(y * map.step, x * map.step)) {
          EXPECT_TRUE(map.cells.contains({x, y})) << "body cell " << x << ", " << y;
        }
    for (const int border_margin : {FeatureParams{}.border_margin, 0}) {
      SCOPED_TRACE(border_margin);
      FeatureParams params;
      params.border_margin = border_margin;
      params.iso_patch_resizing = {map.width, map.height};  // the detector reads the cells only at the grid's size
      FeatureSet boxed, whole;
      FeatureDetector(params).process(map, boxed);
      GeodesicMap whole_grid = map;
      whole_grid.cells = {};
      FeatureDetector(params).process(whole_grid, whole);
      if (border_margin == 0) {
        EXPECT_FALSE(whole.points.empty());  // the default margin may drop every end at the edge
      }
      expectSameFeatures(whole, boxed);
    }
  }
}

TEST(Features, RealFramesHaveHeadAndBothHands) {
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  const char* render_dir = std::getenv("OPENSF_RENDER_DIR");  // set it to look at the frames
  for (const bool protrusions : {false, true})  // the default, and with the protrusions' points
  for (const FrameTruth& truth : kSkeltrack) {
    SCOPED_TRACE(std::string(truth.file) + (protrusions ? " with protrusions" : ""));
    const cv::Mat1w depth = readDepthPng(dir / truth.file);
    ParamSet params;
    params.features.protrusions = protrusions;
    if (const char* set = std::getenv("OPENSF_TEST_SET")) ParamTable(params).setFromText(set);  // experiments
    Pipeline pipeline(params, CameraIntrinsics::kinectV1(depth.cols, depth.rows));
    // The frames are background-removed: an empty first frame is the
    // background, so every valid pixel of the next one is foreground.
    FrameResult r;
    Frame frame;
    frame.depth = cv::Mat1w(depth.size(), std::uint16_t{0});
    pipeline.process(frame, r);
    EXPECT_EQ(r.segment.user_pixels, 0);
    frame.depth = depth;
    frame.index = 1;
    pipeline.process(frame, r);
    if (render_dir)
      render(depth, r, truth, std::filesystem::path(render_dir) / ((protrusions ? "protrusions-" : "") + std::string(truth.file)));
    ASSERT_TRUE(r.features.has_torso);
    int spurious = 0;
    bool head = false, left = false, right = false;
    for (const auto& f : r.features.points) {
      const cv::Point p(f.pixel);
      const bool h = truth.head.contains(p), l = truth.left_hand.contains(p), rt = truth.right_hand.contains(p);
      head |= h;
      left |= l;
      right |= rt;
      spurious += !(h || l || rt);
      EXPECT_TRUE(std::isfinite(f.geodesic) && f.position.allFinite());
    }
    EXPECT_TRUE(head) << "no head feature";
    EXPECT_TRUE(left) << "no feature on the hand on the image's left";
    EXPECT_TRUE(right) << "no feature on the hand on the image's right";
    EXPECT_LE(spurious, 2);
  }
}

TEST(Features, TwoPeopleFrameHasNoFeatureOnThePersonBehind) {
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  const cv::Mat1w depth = readDepthPng(dir / "depth-data-1399145206.png");
  Pipeline pipeline(ParamSet{}, CameraIntrinsics::kinectV1(depth.cols, depth.rows));
  FrameResult r;
  Frame frame;
  frame.depth = cv::Mat1w(depth.size(), std::uint16_t{0});
  pipeline.process(frame, r);
  frame.depth = depth;
  pipeline.process(frame, r);
  EXPECT_GT(r.segment.user_pixels, 10000);
  // The person behind (1.8-1.9 m) overlaps the front one (1.2-1.3 m, a hand
  // raised at 0.9 m) in the image and shares the mask, but no island that far
  // behind is bridged: the features are the front person's head and hand.
  const auto has = [&](auto&& where) { return std::any_of(r.features.points.begin(), r.features.points.end(), where); };
  EXPECT_TRUE(has([](const FeaturePoint& f) { return f.position.z() > 1.2f && f.position.z() < 1.45f && f.position.y() < -0.25f; }))
      << "the front person's head";
  EXPECT_TRUE(has([](const FeaturePoint& f) { return f.position.z() < 1.0f; })) << "the raised hand";
  for (const FeaturePoint& f : r.features.points) EXPECT_LT(f.position.z(), 1.6f) << "a feature on the person behind";
}

}  // namespace
}  // namespace opensf
