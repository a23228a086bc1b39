#pragma once
// Sets every element of a matrix, row by row, without allocating:
// cv::Mat::setTo (OpenCV 4.6) allocates on every call, and the stages clear
// their buffers every frame.
#include <algorithm>

#include <opencv2/core.hpp>

namespace opensf {

template <class T>
void fillMat(cv::Mat_<T>& m, const T& value) {
  for (int r = 0; r < m.rows; ++r) std::fill_n(m.template ptr<T>(r), m.cols, value);
}

// Calls `f` on the pieces of `area` outside `keep`: the rows above and below
// `keep`, and beside it on its rows (the whole of `area` when they do not
// overlap). Pieces may be empty. Clears a buffer but for what is written next.
template <class F>
void forEachPieceOutside(cv::Rect area, cv::Rect keep, F&& f) {
  keep &= area;
  if (keep.empty()) {
    f(area);
    return;
  }
  f(cv::Rect(area.x, area.y, area.width, keep.y - area.y));
  f(cv::Rect(area.x, keep.y + keep.height, area.width, area.y + area.height - keep.y - keep.height));
  f(cv::Rect(area.x, keep.y, keep.x - area.x, keep.height));
  f(cv::Rect(keep.x + keep.width, keep.y, area.x + area.width - keep.x - keep.width, keep.height));
}

}  // namespace opensf
