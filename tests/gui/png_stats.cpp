// Prints "WIDTH HEIGHT STDDEV" of a PNG (the largest per-channel standard
// deviation), so the GUI tests can tell a drawn window from a blank one.
// "png_stats diff A.png B.png X Y W H" prints how many pixels of that
// rectangle differ between two screenshots (a view that changed or not).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace {

cv::Mat read(const char* file) {
  cv::Mat image = cv::imread(file, cv::IMREAD_COLOR);
  if (image.empty()) {
    std::fprintf(stderr, "png_stats: cannot read %s\n", file);
    std::exit(1);
  }
  return image;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 8 && std::string_view(argv[1]) == "diff") {
    const cv::Mat a = read(argv[2]), b = read(argv[3]);
    const cv::Rect rect(std::atoi(argv[4]), std::atoi(argv[5]), std::atoi(argv[6]), std::atoi(argv[7]));
    const cv::Rect inside = rect & cv::Rect(0, 0, a.cols, a.rows) & cv::Rect(0, 0, b.cols, b.rows);
    if (inside != rect) {
      std::fprintf(stderr, "png_stats: the rectangle is not inside both images\n");
      return 1;
    }
    cv::Mat diff;
    cv::absdiff(a(rect), b(rect), diff);
    cv::Mat channels[3];
    cv::split(diff, channels);
    std::printf("%d\n", cv::countNonZero(channels[0] | channels[1] | channels[2]));
    return 0;
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: png_stats FILE.png | png_stats diff A.png B.png X Y W H\n");
    return 2;
  }
  const cv::Mat image = read(argv[1]);
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev);
  std::printf("%d %d %.2f\n", image.cols, image.rows, std::max({stddev[0], stddev[1], stddev[2]}));
  return 0;
}
