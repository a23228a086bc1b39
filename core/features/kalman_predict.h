#pragma once
// cv::KalmanFilter::predict() (no control) for a 6-state filter, on plain
// arrays: x' = A x, P' = (A P) A^T + Q, with the same products summed in the
// same double accumulators, in the same order, as OpenCV 4.6's gemm for these
// sizes (GEMMSingleMul<float, double>), so the same floats come out
// (tests/test_tracker.cpp compares them bit for bit with cv::KalmanFilter).
// The tracker predicts every track every frame; through cv::KalmanFilter each
// prediction was three gemm calls and four copies, about 7,000 instructions.
#include <array>

namespace opensf {

using KalmanMatrix6 = std::array<float, 36>;  // row-major 6 x 6
using KalmanState6 = std::array<float, 6>;

// The dot product of two 6-float rows as gemm sums a row against a row:
// four accumulators (k = 0..3), the rest added to the first.
inline double gemmRowDot6(const float* u, const float* v) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  s0 += double(u[0]) * double(v[0]);
  s1 += double(u[1]) * double(v[1]);
  s2 += double(u[2]) * double(v[2]);
  s3 += double(u[3]) * double(v[3]);
  s0 += double(u[4]) * double(v[4]);
  s0 += double(u[5]) * double(v[5]);
  return s0 + s1 + s2 + s3;
}

// `a` is the transition matrix, `q` the process noise covariance; `x` and
// `p` (statePost and errorCovPost) become the prediction (statePre and
// errorCovPre, which OpenCV also copies into statePost and errorCovPost).
inline void kalmanPredict6(const KalmanMatrix6& a, const KalmanMatrix6& q, KalmanState6& x, KalmanMatrix6& p) {
  // A x: gemm takes a product with one column as A * (x^T)^T: row against row.
  KalmanState6 nx;
  for (int i = 0; i < 6; ++i)
    nx[static_cast<std::size_t>(i)] = static_cast<float>(gemmRowDot6(a.data() + 6 * i, x.data()) * 1.0);
  x = nx;
  // temp1 = A P: one accumulator per element, k ascending.
  KalmanMatrix6 t;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      double s = 0;
      for (int k = 0; k < 6; ++k) s += double(a[static_cast<std::size_t>(6 * i + k)]) * double(p[static_cast<std::size_t>(6 * k + j)]);
      t[static_cast<std::size_t>(6 * i + j)] = static_cast<float>(s * 1.0);
    }
  // temp1 A^T + Q: rows of temp1 against rows of A, then Q added in double.
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const double s = gemmRowDot6(t.data() + 6 * i, a.data() + 6 * j) * 1.0;
      p[static_cast<std::size_t>(6 * i + j)] = static_cast<float>(s + double(q[static_cast<std::size_t>(6 * i + j)]) * 1.0);
    }
}

}  // namespace opensf
