#include "core/session/state_cache.h"

#include <cstdlib>
#include <cstring>
#include <iterator>
#include <unordered_set>

namespace opensf {
namespace {

// Consecutive states often hold the same image (the "first" background, the
// median samples once learnt): keep one copy of the pixels. Safe because a
// kept state is never written to: restoreState() copies out of it.
void shareIfEqual(const cv::Mat& kept, cv::Mat& fresh) {
  if (kept.empty() || fresh.empty() || kept.data == fresh.data) return;
  if (kept.size != fresh.size || kept.type() != fresh.type() || !kept.isContinuous() || !fresh.isContinuous()) return;
  if (std::memcmp(kept.data, fresh.data, kept.total() * kept.elemSize()) == 0) fresh = kept;
}

void shareWith(const PipelineState& kept, PipelineState& fresh) {
  shareIfEqual(kept.segmenter.background.background, fresh.segmenter.background.background);
  shareIfEqual(kept.segmenter.background.running, fresh.segmenter.background.running);
  shareIfEqual(kept.segmenter.background.samples, fresh.segmenter.background.samples);
  shareIfEqual(kept.segmenter.user_map, fresh.segmenter.user_map);
}

// Every image a state holds; a new temporal field with pixels belongs here
// too, or the byte budget does not see it.
template <class F>
void forEachImage(const PipelineState& state, F&& f) {
  f(state.segmenter.background.background);
  f(state.segmenter.background.running);
  f(state.segmenter.background.samples);
  f(state.segmenter.user_map);
}

}  // namespace

void PipelineStateCache::clear() {
  states_.clear();
  bytes_ = 0;
}

bool PipelineStateCache::wants(std::int64_t index, std::int64_t focus) const {
  if (std::llabs(index - focus) <= policy_.dense_frames) return true;
  return policy_.keyframe_interval > 0 && index % policy_.keyframe_interval == 0;
}

void PipelineStateCache::store(std::int64_t index, PipelineState state, std::int64_t focus) {
  if (!wants(index, focus)) return;
  auto next = states_.lower_bound(index);
  if (next != states_.begin()) shareWith(std::prev(next)->second, state);
  if (next != states_.end() && next->first != index) shareWith(next->second, state);
  states_.insert_or_assign(index, std::move(state));
  prune(focus);
}

const PipelineState* PipelineStateCache::latestAtOrBefore(std::int64_t index, std::int64_t& found_index) const {
  auto it = states_.upper_bound(index);
  if (it == states_.begin()) return nullptr;
  --it;
  found_index = it->first;
  return &it->second;
}

void PipelineStateCache::dropAfter(std::int64_t index) {
  states_.erase(states_.upper_bound(index), states_.end());
  recount();
}

void PipelineStateCache::prune(std::int64_t focus) {
  for (auto it = states_.begin(); it != states_.end();)
    it = wants(it->first, focus) ? std::next(it) : states_.erase(it);
  recount();
  // Over budget: the state furthest from the frame on show goes first (it is
  // the least likely to be asked for, and the replay from its neighbour is
  // what it costs).
  while (bytes_ > policy_.max_bytes && !states_.empty()) {
    const auto first = states_.begin();
    const auto last = std::prev(states_.end());
    states_.erase(focus - first->first >= last->first - focus ? first : last);
    recount();
  }
}

void PipelineStateCache::recount() {
  std::unordered_set<const void*> seen;
  bytes_ = 0;
  for (const auto& [index, state] : states_) {
    forEachImage(state, [&](const cv::Mat& m) {
      if (!m.empty() && seen.insert(m.datastart).second) bytes_ += m.total() * m.elemSize();
    });
    bytes_ += state.tracker.tracks.capacity() * sizeof(Track);
  }
}

}  // namespace opensf
