// SquareMorphology against cv::dilate/cv::erode (MORPH_RECT, BORDER_CONSTANT):
// the ProtrusionFinder's closing moved from one to the other and its output
// must not change by a bit.
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/util/square_morphology.h"

namespace opensf {
namespace {

// Cells in [-1, 3) metres, about a third of them exactly 0 (off the body);
// negative ones make a border of 0 matter for the dilation.
cv::Mat1f randomGrid(cv::RNG& rng, int rows, int cols) {
  cv::Mat1f grid(rows, cols);
  rng.fill(grid, cv::RNG::UNIFORM, -1.0, 3.0);
  for (float& cell : grid)
    if (rng.uniform(0, 3) == 0) cell = 0.0f;
  return grid;
}

bool sameBytes(const cv::Mat1f& a, const cv::Mat1f& b) {
  if (a.size() != b.size()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr<float>(y), b.ptr<float>(y), sizeof(float) * static_cast<std::size_t>(a.cols)) != 0)
      return false;
  return true;
}

struct Expected {
  cv::Mat1f dilated, eroded;
};

Expected withOpenCv(const cv::Mat1f& in, int half, float border) {
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {2 * half + 1, 2 * half + 1});
  Expected e;
  cv::dilate(in, e.dilated, kernel, {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(border));
  cv::erode(in, e.eroded, kernel, {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(border));
  return e;
}

TEST(SquareMorphology, MatchesOpenCvByteForByte) {
  cv::RNG rng(13);
  // One object for every case, as the ProtrusionFinder keeps it: buffers
  // reused across sizes and windows must not leak one call into the next.
  SquareMorphology morphology;
  const cv::Size sizes[] = {{160, 120}, {33, 17}, {7, 5}, {1, 1}, {1, 9}, {13, 1}, {2, 40}};
  const int halves[] = {0, 1, 2, 3, 5, 8, 16, 31, 100};  // up to past the grid's width and height
  const float borders[] = {0.0f, 1e6f, 0.5f, -2.0f};
  for (const cv::Size size : sizes)
    for (const int half : halves)
      for (const float border : borders) {
        SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height) + " half " +
                     std::to_string(half) + " border " + std::to_string(border));
        const cv::Mat1f in = randomGrid(rng, size.height, size.width);
        const Expected expected = withOpenCv(in, half, border);
        cv::Mat1f dilated, eroded;
        morphology.dilate(in, dilated, half, border);
        morphology.erode(in, eroded, half, border);
        EXPECT_TRUE(sameBytes(dilated, expected.dilated)) << "dilation";
        EXPECT_TRUE(sameBytes(eroded, expected.eroded)) << "erosion";
      }
}

// The ProtrusionFinder's own sequence: depth with zeros off the body, dilated
// with a border of 0, far where nothing is around, eroded with a border of far.
TEST(SquareMorphology, ClosingOfADepthGridMatchesOpenCv) {
  constexpr float kFar = 1e6f;
  cv::RNG rng(5);
  SquareMorphology morphology;
  for (int round = 0; round < 20; ++round) {
    cv::Mat1f depth = randomGrid(rng, 120, 160);
    for (float& z : depth) z = z < 0 ? 0.0f : z;
    // A body that touches some of the grid's edges, in front of nothing.
    const int half = rng.uniform(1, 32);
    const cv::Rect body(rng.uniform(-20, 100), rng.uniform(-20, 80), rng.uniform(10, 90), rng.uniform(10, 90));
    cv::Mat1f masked(depth.size(), 0.0f);
    depth(body & cv::Rect({}, depth.size())).copyTo(masked(body & cv::Rect({}, depth.size())));
    SCOPED_TRACE("round " + std::to_string(round) + " half " + std::to_string(half));

    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {2 * half + 1, 2 * half + 1});
    cv::Mat1f expected;
    cv::dilate(masked, expected, kernel, {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    for (float& z : expected) z = z <= 0 ? kFar : z;
    cv::erode(expected, expected, kernel, {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(kFar));

    cv::Mat1f closed;
    morphology.dilate(masked, closed, half, 0.0f);
    for (float& z : closed) z = z <= 0 ? kFar : z;
    morphology.erode(closed, closed, half, kFar);  // in place, as allowed
    EXPECT_TRUE(sameBytes(closed, expected));
  }
}

// Views into a larger grid (a row step longer than the width) in and out:
// the view's edges are the grid's edges (OpenCV would read the cells around
// a view unless told BORDER_ISOLATED, so it is given a copy).
TEST(SquareMorphology, ReadsAndWritesSubmatrices) {
  cv::RNG rng(7);
  const cv::Mat1f big = randomGrid(rng, 50, 60);
  const cv::Mat1f in = big(cv::Rect(5, 3, 41, 29));
  cv::Mat1f canvas(40, 70, 9.0f);
  cv::Mat1f out = canvas(cv::Rect(10, 4, 41, 29));
  SquareMorphology morphology;
  morphology.dilate(in, out, 4, 0.0f);
  EXPECT_TRUE(sameBytes(out, withOpenCv(in.clone(), 4, 0.0f).dilated));
  EXPECT_EQ(out.data, canvas(cv::Rect(10, 4, 41, 29)).data) << "written into the view, not a new buffer";
  morphology.erode(in, out, 6, 1e6f);
  EXPECT_TRUE(sameBytes(out, withOpenCv(in.clone(), 6, 1e6f).eroded));
  EXPECT_EQ(cv::countNonZero(canvas != 9.0f), cv::countNonZero(out != 9.0f)) << "nothing outside the view";
}

}  // namespace
}  // namespace opensf
