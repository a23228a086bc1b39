#pragma once
// The per-stage timings of the last frames the session showed, oldest
// first, for the timing plots. A bounded value the UI copies.
#include <cstddef>
#include <cstdint>
#include <deque>

#include "core/pipeline/frame_result.h"

namespace opensf {

struct TimingSample {
  std::int64_t frame_index = 0;
  StageTimes times;
};

class TimingHistory {
 public:
  explicit TimingHistory(std::size_t capacity = 300) : capacity_(capacity) {}

  void push(const TimingSample& sample) {
    samples_.push_back(sample);
    while (samples_.size() > capacity_) samples_.pop_front();
  }
  void clear() { samples_.clear(); }
  const std::deque<TimingSample>& samples() const { return samples_; }
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  std::deque<TimingSample> samples_;
};

}  // namespace opensf
