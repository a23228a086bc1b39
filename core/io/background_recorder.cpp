#include "core/io/background_recorder.h"

#include "core/util/error.h"

namespace opensf {

BackgroundRecorder::BackgroundRecorder(const std::filesystem::path& folder, RecordingHeader header,
                                       std::size_t queue_size)
    : writer_(folder, std::move(header)),
      queue_(queue_size, FrameQueue::WhenFull::Block),
      thread_([this] { run(); }) {}

BackgroundRecorder::~BackgroundRecorder() { stop(); }

namespace {

// A deep copy: the caller may reuse its buffers for the next frame.
Frame deepCopy(const Frame& frame) {
  Frame copy;
  copy.depth = frame.depth.clone();
  copy.color = frame.color.clone();
  copy.index = frame.index;
  copy.timestamp = frame.timestamp;
  copy.truth = frame.truth;
  if (copy.truth) copy.truth->person_mask = copy.truth->person_mask.clone();
  return copy;
}

}  // namespace

void BackgroundRecorder::record(const Frame& frame) {
  Frame copy = deepCopy(frame);
  std::lock_guard lock(mutex_);
  ++stats_.offered;
  if (!stats_.error.empty() || !queue_.tryPush(copy)) ++stats_.dropped;
}

void BackgroundRecorder::recordWaiting(const Frame& frame) {
  {
    std::lock_guard lock(mutex_);
    ++stats_.offered;
    if (!stats_.error.empty()) {
      ++stats_.dropped;
      return;
    }
  }
  if (!queue_.push(deepCopy(frame))) {
    std::lock_guard lock(mutex_);
    ++stats_.dropped;
  }
}

void BackgroundRecorder::run() {
  while (auto frame = queue_.pop()) {
    {
      std::lock_guard lock(mutex_);
      if (!stats_.error.empty()) {
        ++stats_.dropped;
        continue;
      }
    }
    try {
      writer_.write(*frame);
      std::lock_guard lock(mutex_);
      ++stats_.written;
    } catch (const Error& e) {
      std::lock_guard lock(mutex_);
      stats_.error = e.what();
      ++stats_.dropped;
    }
  }
}

BackgroundRecorder::Stats BackgroundRecorder::stop() {
  queue_.close();
  if (thread_.joinable()) thread_.join();
  try {
    writer_.close();
  } catch (const Error& e) {
    std::lock_guard lock(mutex_);
    if (stats_.error.empty()) stats_.error = e.what();
  }
  return stats();
}

BackgroundRecorder::Stats BackgroundRecorder::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace opensf
