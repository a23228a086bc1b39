#pragma once
// The pipeline's temporal state as it was just before each frame on the first
// pass, kept so that stepping back, seeking or re-processing a frame restores
// it instead of replaying the recording from frame 0. Bounded: every frame
// near the one on show, a keyframe every so often further away, and a byte
// budget that drops the states furthest from the frame on show first. A state
// that is not kept is rebuilt by replaying from the nearest one before it.
#include <cstddef>
#include <cstdint>
#include <map>

#include "core/pipeline/pipeline.h"

namespace opensf {

struct StateCachePolicy {
  std::int64_t dense_frames = 300;      // every frame within this distance of the frame on show
  std::int64_t keyframe_interval = 30;  // beyond it, frames whose index is a multiple of this
  std::size_t max_bytes = std::size_t{512} << 20;
};

class PipelineStateCache {
 public:
  explicit PipelineStateCache(StateCachePolicy policy = {}) : policy_(policy) {}

  const StateCachePolicy& policy() const { return policy_; }
  void clear();
  bool contains(std::int64_t index) const { return states_.count(index) != 0; }
  // Whether store() would keep the state before frame `index` (so a caller
  // can skip taking it).
  bool wants(std::int64_t index, std::int64_t focus) const;

  // Keeps `state` (the state before frame `index`) if the policy wants it,
  // then drops what the policy no longer wants around `focus` (the frame on
  // show). Images equal to the neighbouring state's share its pixels.
  void store(std::int64_t index, PipelineState state, std::int64_t focus);
  // The kept state with the largest index <= `index`; nullptr when none.
  const PipelineState* latestAtOrBefore(std::int64_t index, std::int64_t& found_index) const;
  // Forgets the states of frames after `index`: they were computed with
  // parameters that have since changed.
  void dropAfter(std::int64_t index);

  std::size_t size() const { return states_.size(); }
  std::size_t bytes() const { return bytes_; }  // pixels held, shared images counted once

 private:
  void prune(std::int64_t focus);
  void recount();

  StateCachePolicy policy_;
  std::map<std::int64_t, PipelineState> states_;
  std::size_t bytes_ = 0;
};

}  // namespace opensf
