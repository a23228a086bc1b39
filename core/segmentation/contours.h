#pragma once
// External contours of a binary image and the filled polygon of one, over
// buffers kept from frame to frame. cv::findContours (OpenCV 4.6) allocates on
// every call (a bordered copy of the image, a CvMemStorage and its blocks, the
// scanner, the output vectors) and so does cv::fillPoly (its edge list); the
// segmenter runs both every frame and must not allocate in steady state.
//
// ContourTracer gives exactly what cv::findContours(RETR_EXTERNAL,
// CHAIN_APPROX_NONE) gives: the same contours, in the same order, each with
// the same points from the same starting point (Suzuki and Abe's border
// following, as OpenCV implements it). fillContour gives exactly
// cv::fillPoly(LINE_8) of such a contour. tests/test_contours.cpp checks both
// against OpenCV on random images.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace opensf {

class ContourTracer {
 public:
  // The outer borders of the 8-connected components of the non-zero pixels of
  // `image`, every point shifted by `offset`; components inside another one's
  // hole are not listed (RETR_EXTERNAL). `contours` is resized to the count;
  // its inner vectors keep their capacity (surplus ones are kept here for the
  // next frame), so frames seen before allocate nothing.
  void trace(const cv::Mat1b& image, cv::Point offset, std::vector<std::vector<cv::Point>>& contours);

 private:
  void follow(int start, cv::Point origin, std::vector<cv::Point>& points);

  cv::Mat1b work_;  // the image with a zero border, 0/1, then the border marks
  int stride_ = 0;
  std::vector<cv::Point> points_;  // every contour's points, in the order found
  std::vector<int> starts_;        // where each contour begins in points_
  std::vector<std::vector<cv::Point>> spare_;
};

// cv::fillPoly(image, {contour}, value, LINE_8) for a closed contour inside
// the image whose consecutive points (and last and first) are 8-neighbours,
// as the tracer gives them; its buffers are reused from call to call.
class ContourFiller {
 public:
  void fill(cv::Mat1b& image, const std::vector<cv::Point>& contour, std::uint8_t value);

 private:
  std::vector<int> row_start_;   // per contour row: first crossing in crossings_
  std::vector<int> crossings_;   // x of every edge crossing a row, grouped by row
};

}  // namespace opensf
