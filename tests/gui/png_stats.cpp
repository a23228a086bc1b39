// Prints "WIDTH HEIGHT STDDEV" of a PNG (the largest per-channel standard
// deviation), so the GUI tests can tell a drawn window from a blank one.
#include <algorithm>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: png_stats FILE.png\n");
    return 2;
  }
  const cv::Mat image = cv::imread(argv[1], cv::IMREAD_COLOR);
  if (image.empty()) {
    std::fprintf(stderr, "png_stats: cannot read %s\n", argv[1]);
    return 1;
  }
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev);
  std::printf("%d %d %.2f\n", image.cols, image.rows, std::max({stddev[0], stddev[1], stddev[2]}));
  return 0;
}
