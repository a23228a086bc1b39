// The workbench's hover lines as pure functions of a hand-made FrameResult:
// every reason a pixel is in or out of the tracked user, the geodesic
// distance, the depth pixel's reading and 3D point.
#include <gtest/gtest.h>

#include "core/pipeline/pixel_explanation.h"

namespace opensf {
namespace {

using V = SegmentationVerdict;

// One row of pixels, one per case; background model at 2000 mm; the
// tracked user is 1. The images are what the segmenter would leave.
FrameResult segmentedRow() {
  FrameResult r;
  r.depth = cv::Mat1w(1, 8, std::uint16_t{1000});
  r.background = cv::Mat1w(1, 8, std::uint16_t{2000});
  r.segment.foreground = cv::Mat1b(1, 8, std::uint8_t{0});
  r.segment.user_map = cv::Mat1b(1, 8, std::uint8_t{0});
  r.segment.user_mask = cv::Mat1b(1, 8, std::uint8_t{0});
  r.segment.user_id = 1;
  r.depth(0, 0) = 0;     // 0: no reading
  r.depth(0, 1) = 2000;  // 1: exactly the background
  r.depth(0, 2) = 1900;  // 2: 100 mm in front of it, below the 150 mm threshold
  //                        3: 1000 mm in front, but erosion/median removed it
  r.segment.foreground(0, 4) = 255;  // 4: foreground in the tracked user
  r.segment.user_map(0, 4) = 1;
  r.segment.user_mask(0, 4) = 255;
  r.segment.user_map(0, 5) = 1;  // 5: a hole in the tracked user's contour, filled
  r.segment.user_mask(0, 5) = 255;
  r.segment.foreground(0, 6) = 255;  // 6: foreground in user 2's contour
  r.segment.user_map(0, 6) = 2;
  r.segment.foreground(0, 7) = 255;  // 7: foreground in no person-sized contour
  return r;
}

TEST(PixelExplanation, SaysWhyEachPixelIsInOrOutOfTheTrackedUser) {
  const FrameResult r = segmentedRow();
  const struct {
    int u;
    V verdict;
    bool in;
    const char* says;
  } cases[] = {
      {0, V::OutNoReading, false, "out: no reading"},
      {1, V::OutBelowThreshold, false, "= 0 mm <= threshold 150 mm"},
      {2, V::OutBelowThreshold, false, "= 100 mm <= threshold 150 mm"},
      {3, V::OutRemovedByFilter, false, "removed by erosion/median"},
      {4, V::InTrackedUser, true, "in: the tracked user (1)"},
      {5, V::InTrackedUserFilled, true, "a hole inside the contour, filled"},
      {6, V::OutOtherUser, false, "out: user 2, not the tracked user (1)"},
      {7, V::OutSmallContour, false, "not in a person-sized contour"},
  };
  for (const auto& c : cases) {
    const SegmentationPixelInfo info = explainSegmentationPixel(r, {c.u, 0}, 0.15);
    EXPECT_EQ(info.verdict, c.verdict) << "pixel " << c.u << ": " << info.text;
    EXPECT_EQ(info.in, c.in) << "pixel " << c.u;
    EXPECT_NE(info.text.find(c.says), std::string::npos) << "pixel " << c.u << ": " << info.text;
    EXPECT_EQ(info.background_mm, 2000);
  }
}

TEST(PixelExplanation, TheThresholdDecidesBetweenBelowThresholdAndRemovedByTheFilter) {
  const FrameResult r = segmentedRow();
  // 100 mm in front of the background passes a 50 mm threshold: the filter removed it.
  const SegmentationPixelInfo info = explainSegmentationPixel(r, {2, 0}, 0.05);
  EXPECT_EQ(info.verdict, V::OutRemovedByFilter) << info.text;
  EXPECT_NE(info.text.find("100 mm > threshold"), std::string::npos) << info.text;
}

TEST(PixelExplanation, WithoutABackgroundModelOutIsTheFarRangeOrAnEdge) {
  FrameResult r = segmentedRow();
  r.background.release();  // background method none
  SegmentationPixelInfo info = explainSegmentationPixel(r, {3, 0}, 0.15);
  EXPECT_EQ(info.verdict, V::OutBackground) << info.text;
  EXPECT_EQ(info.background_mm, -1);
  EXPECT_NE(info.text.find("background method none"), std::string::npos) << info.text;
  info = explainSegmentationPixel(r, {4, 0}, 0.15);
  EXPECT_EQ(info.verdict, V::InTrackedUser) << info.text;
  info = explainSegmentationPixel(r, {7, 0}, 0.15);
  EXPECT_EQ(info.verdict, V::OutSmallContour) << info.text;
}

TEST(PixelExplanation, WhereTheBackgroundHasNoReadingOnlyTheFilterRemovesAPixel) {
  FrameResult r = segmentedRow();
  r.background(0, 3) = 0;  // never masks: only the filter can have removed it
  const SegmentationPixelInfo info = explainSegmentationPixel(r, {3, 0}, 0.15);
  EXPECT_EQ(info.verdict, V::OutRemovedByFilter) << info.text;
  EXPECT_NE(info.text.find("the background has no reading here"), std::string::npos) << info.text;
}

TEST(PixelExplanation, GeodesicHoverGivesTheDistanceIslandAndPatch) {
  FrameResult r;
  GeodesicMap& m = r.geodesic;
  m.width = 4;
  m.height = 2;
  m.step = 2;
  m.source = {0, 0};
  m.distance_padded = cv::Mat1f(m.height + 2, m.width + 2, -1.0f);
  m.islands = cv::Mat1b(m.height, m.width, std::uint8_t{0});
  m.distance_padded.ptr<float>(0)[m.index(0, 0)] = 0.0f;
  m.distance_padded.ptr<float>(0)[m.index(1, 0)] = 0.25f;
  m.distance_padded.ptr<float>(0)[m.index(2, 1)] = 0.5f;  // a bridged island
  m.islands(1, 2) = 255;
  m.islands(1, 3) = 255;  // an island never reached
  r.features.patches = cv::Mat1i(1, 2, -1);  // half the working grid's size
  r.features.patches(0, 0) = 3;

  GeodesicPixelInfo info = explainGeodesicPixel(r, {1, 0});
  ASSERT_TRUE(info.distance);
  EXPECT_FLOAT_EQ(*info.distance, 0.25f);
  EXPECT_EQ(info.input, cv::Point(2, 0));
  EXPECT_EQ(info.patch, 3);
  EXPECT_FALSE(info.island);
  EXPECT_NE(info.text.find("geodesic 0.250 m, patch 3"), std::string::npos) << info.text;

  info = explainGeodesicPixel(r, {2, 1});
  ASSERT_TRUE(info.distance);
  EXPECT_FLOAT_EQ(*info.distance, 0.5f);
  EXPECT_TRUE(info.island);
  EXPECT_EQ(info.patch, -1);
  EXPECT_NE(info.text.find("island (bridged)"), std::string::npos) << info.text;

  info = explainGeodesicPixel(r, {3, 1});
  EXPECT_FALSE(info.distance);
  EXPECT_NE(info.text.find("not on the body or not reached (island)"), std::string::npos) << info.text;
}

TEST(PixelExplanation, DepthHoverGivesTheReadingAndThe3DPoint) {
  FrameResult r;
  r.intrinsics = CameraIntrinsics::kinectV1(640, 480);
  r.depth = cv::Mat1w(480, 640, std::uint16_t{0});
  r.depth(100, 20) = 1500;
  DepthPixelInfo info = explainDepthPixel(r, {20, 100});
  EXPECT_EQ(info.depth_mm, 1500);
  ASSERT_TRUE(info.point);
  // Up and left of the principal point: x and y negative (x right, y down).
  EXPECT_FLOAT_EQ(info.point->z(), 1.5f);
  EXPECT_NEAR(info.point->x(), (20 - r.intrinsics.cx) / r.intrinsics.fx * 1.5, 1e-5);
  EXPECT_LT(info.point->y(), 0.0f);
  EXPECT_NE(info.text.find("(u,v) = (20, 100)  1500 mm"), std::string::npos) << info.text;

  info = explainDepthPixel(r, {0, 0});
  EXPECT_FALSE(info.point);
  EXPECT_NE(info.text.find("no reading"), std::string::npos) << info.text;
}

}  // namespace
}  // namespace opensf
