#include "core/sources/prefetcher.h"

#include <chrono>

namespace opensf {

Prefetcher::Prefetcher(Source& source, PlaybackParams playback, std::size_t queue_size)
    : source_(source),
      queue_(queue_size, source.seekable() ? FrameQueue::WhenFull::Block : FrameQueue::WhenFull::DropOldest),
      playback_(playback),
      thread_([this] { run(); }) {}

Prefetcher::~Prefetcher() { stop(); }

void Prefetcher::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  playback_changed_.notify_all();
  queue_.close();
  if (thread_.joinable()) thread_.join();
}

void Prefetcher::setPlayback(const PlaybackParams& playback) {
  {
    std::lock_guard lock(mutex_);
    playback_ = playback;
    pace_start_.reset();  // a new speed or a resume starts a new time reference
  }
  playback_changed_.notify_all();
}

std::optional<Frame> Prefetcher::next() {
  auto frame = queue_.pop();
  if (!frame) {
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(error_);
  }
  return frame;
}

void Prefetcher::waitWhilePaused() {
  std::unique_lock lock(mutex_);
  playback_changed_.wait(lock, [&] { return stopping_ || !playback_.pause || !source_.seekable(); });
}

void Prefetcher::pace(double timestamp) {
  std::unique_lock lock(mutex_);
  const double speed = playback_.speed;
  if (!source_.seekable() || speed <= 0) return;  // live, or as fast as possible
  const auto now = std::chrono::steady_clock::now();
  if (!pace_start_ || speed != pace_speed_ || timestamp < pace_timestamp_) {
    pace_start_ = now;
    pace_timestamp_ = timestamp;
    pace_speed_ = speed;
    return;
  }
  const auto due = *pace_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>((timestamp - pace_timestamp_) / speed));
  // Wakes early on stop or a playback change (then the reference is reset).
  playback_changed_.wait_until(lock, due, [&] { return stopping_ || !pace_start_; });
}

void Prefetcher::run() {
  try {
    Frame frame;
    while (true) {
      waitWhilePaused();
      {
        std::lock_guard lock(mutex_);
        if (stopping_) break;
      }
      if (!source_.read(frame)) {
        bool repeat = false;
        {
          std::lock_guard lock(mutex_);
          repeat = playback_.repeat && !stopping_;
          pace_start_.reset();
        }
        auto* recorded = dynamic_cast<RecordedSource*>(&source_);
        if (!repeat || !recorded || recorded->frameCount() <= 0) break;
        recorded->seek(0);
        continue;
      }
      pace(frame.timestamp);
      if (!queue_.push(std::move(frame))) break;
      frame = Frame{};
    }
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
  }
  queue_.close();
}

}  // namespace opensf
