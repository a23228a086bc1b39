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

}  // namespace opensf
