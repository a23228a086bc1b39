// The segmenter's own contour tracer and polygon fill against OpenCV's
// cv::findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE) and cv::fillPoly(LINE_8)
// on random binary images: blobs with holes, blobs inside holes, thin lines,
// lone pixels, noise, components touching the border.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/segmentation/contours.h"

namespace opensf {
namespace {

cv::Mat1b randomImage(cv::RNG& rng, int w, int h) {
  cv::Mat1b img(h, w, std::uint8_t{0});
  const int blobs = rng.uniform(1, 8);
  for (int i = 0; i < blobs; ++i) {
    const cv::Point c(rng.uniform(-5, w + 5), rng.uniform(-5, h + 5));
    const cv::Size axes(rng.uniform(1, std::max(2, w / 2)), rng.uniform(1, std::max(2, h / 2)));
    cv::ellipse(img, c, axes, rng.uniform(0, 180), 0, 360, cv::Scalar(255), cv::FILLED);
    if (rng.uniform(0, 2)) cv::ellipse(img, c, {axes.width / 2, axes.height / 3}, 0, 0, 360, cv::Scalar(0), cv::FILLED);
    if (rng.uniform(0, 2)) cv::circle(img, c, std::max(1, axes.width / 6), cv::Scalar(255), cv::FILLED);  // inside the hole
  }
  for (int i = rng.uniform(0, 6); i > 0; --i)
    cv::line(img, {rng.uniform(0, w), rng.uniform(0, h)}, {rng.uniform(0, w), rng.uniform(0, h)},
             cv::Scalar(rng.uniform(0, 2) ? 255 : 0), 1, rng.uniform(0, 2) ? cv::LINE_8 : cv::LINE_4);
  // Salt and pepper: lone pixels, pinholes, diagonal touches.
  const double density = rng.uniform(0.0, 0.3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (rng.uniform(0.0, 1.0) < density) img(y, x) = rng.uniform(0, 2) ? 255 : 0;
  return img;
}

TEST(Contours, TracerGivesWhatFindContoursGives) {
  cv::RNG rng(20261214);
  ContourTracer tracer;
  std::vector<std::vector<cv::Point>> ours;
  int compared = 0;
  for (int k = 0; k < 600; ++k) {
    const int w = rng.uniform(1, 120), h = rng.uniform(1, 90);
    // A view into a larger image (not continuous), as the segmenter's region of interest.
    cv::Mat1b parent(h + 6, w + 9, std::uint8_t{255});
    cv::Mat1b img = parent(cv::Rect(4, 3, w, h));
    randomImage(rng, w, h).copyTo(img);
    const cv::Point offset(rng.uniform(-3, 40), rng.uniform(-3, 40));
    std::vector<std::vector<cv::Point>> theirs;
    cv::Mat1b copy = img.clone();
    cv::findContours(copy, theirs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, offset);
    tracer.trace(img, offset, ours);
    ASSERT_EQ(ours.size(), theirs.size()) << "image " << k;
    for (std::size_t i = 0; i < theirs.size(); ++i) ASSERT_EQ(ours[i], theirs[i]) << "image " << k << " contour " << i;
    compared += static_cast<int>(theirs.size());
  }
  EXPECT_GT(compared, 2000);
  // The input is not modified, and an empty image has no contours.
  cv::Mat1b img = randomImage(rng, 50, 40), before = img.clone();
  tracer.trace(img, {0, 0}, ours);
  EXPECT_EQ(cv::countNonZero(img != before), 0);
  tracer.trace(cv::Mat1b(), {0, 0}, ours);
  EXPECT_TRUE(ours.empty());
}

TEST(Contours, FillGivesWhatFillPolyGives) {
  cv::RNG rng(7);
  ContourTracer tracer;
  ContourFiller filler;
  std::vector<std::vector<cv::Point>> contours;
  int compared = 0;
  for (int k = 0; k < 300; ++k) {
    const int w = rng.uniform(1, 120), h = rng.uniform(1, 90);
    tracer.trace(randomImage(rng, w, h), {0, 0}, contours);
    // Every contour filled in turn with its own value, over the ones before.
    cv::Mat1b theirs(h, w, std::uint8_t{0}), ours(h, w, std::uint8_t{0});
    for (std::size_t i = 0; i < contours.size(); ++i) {
      const auto value = static_cast<std::uint8_t>(1 + i % 250);
      const cv::Point* points = contours[i].data();
      const int count = static_cast<int>(contours[i].size());
      cv::fillPoly(theirs, &points, &count, 1, cv::Scalar(value), cv::LINE_8);
      filler.fill(ours, contours[i], value);
      ++compared;
    }
    ASSERT_EQ(cv::countNonZero(ours != theirs), 0) << "image " << k;
  }
  EXPECT_GT(compared, 1000);
}

}  // namespace
}  // namespace opensf
