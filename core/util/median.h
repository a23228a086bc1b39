#pragma once
// The median of a sample: the middle value, or the mean of the two middle
// values of an even count; 0 for none. One definition for every report
// (eval's errors and timings, the feature scores, the bench).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace opensf {

template <class T>
double median(std::vector<T> values) {
  if (values.empty()) return 0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2) return static_cast<double>(*mid);
  return 0.5 * (static_cast<double>(*mid) + static_cast<double>(*std::max_element(values.begin(), mid)));
}

}  // namespace opensf
