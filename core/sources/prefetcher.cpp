#include "core/sources/prefetcher.h"

#include <algorithm>

namespace opensf {
namespace {

// Falling further behind than this (a slow consumer, a debugger stop)
// restarts the pacing clock instead of racing through frames to catch up.
constexpr auto kMaxLag = std::chrono::milliseconds(250);
// Gaps between timestamps outside (0, kMaxGap] seconds are not trusted for
// pacing (a wrap to the first frame, a broken clock); 1/fps is used instead.
constexpr double kMaxGap = 5.0;

}  // namespace

Prefetcher::Prefetcher(Source& source, PlaybackParams playback, std::size_t queue_size, ReadyCallback on_ready,
                       std::optional<double> paced_after)
    : source_(source),
      queue_(queue_size, source.seekable() ? FrameQueue::WhenFull::Block : FrameQueue::WhenFull::DropOldest),
      on_ready_(std::move(on_ready)),
      playback_(playback),
      last_due_(paced_after ? std::optional(Clock::now()) : std::nullopt),
      last_timestamp_(paced_after.value_or(0.0)),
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

// A new speed applies from the gap being waited for on; the pacing clock
// keeps running, so a speed change does not make a frame jump.
void Prefetcher::setPlayback(const PlaybackParams& playback) {
  {
    std::lock_guard lock(mutex_);
    playback_ = playback;
  }
  playback_changed_.notify_all();
}

void Prefetcher::rethrowError() {
  std::lock_guard lock(mutex_);
  if (error_) std::rethrow_exception(error_);
}

std::optional<Frame> Prefetcher::next() {
  auto frame = queue_.pop();
  if (!frame) rethrowError();
  return frame;
}

std::optional<Frame> Prefetcher::nextFor(std::chrono::milliseconds timeout) {
  auto frame = queue_.popFor(timeout);
  if (!frame && queue_.closed()) rethrowError();
  return frame;
}

std::optional<Frame> Prefetcher::tryNext() {
  auto frame = queue_.tryPop();
  if (!frame && queue_.closed()) rethrowError();
  return frame;
}

void Prefetcher::waitWhilePaused() {
  std::unique_lock lock(mutex_);
  if (!playback_.pause || !source_.seekable()) return;
  playback_changed_.wait(lock, [&] { return stopping_ || !playback_.pause; });
  last_due_.reset();  // a resume shows the next frame at once
}

// Frame by frame: each frame is due one timestamp gap (over the speed) after
// the one before it was due.
void Prefetcher::pace(double timestamp) {
  std::unique_lock lock(mutex_);
  const auto now = Clock::now();
  const bool paced = source_.seekable() && playback_.speed > 0;  // not live, not as fast as possible
  if (!paced || !last_due_) {
    last_due_ = now;
    last_timestamp_ = timestamp;
    return;
  }
  double gap = timestamp - last_timestamp_;
  if (gap <= 0 || gap > kMaxGap) gap = 1.0 / std::max(1.0, source_.info().fps);
  Clock::time_point previous = *last_due_;
  const auto dueAt = [&] {
    return previous + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(gap / playback_.speed));
  };
  if (now - dueAt() > kMaxLag) previous = now - std::chrono::duration_cast<Clock::duration>(
                                                    std::chrono::duration<double>(gap / playback_.speed));
  // Wakes on stop or a playback change (a new speed moves the due time).
  while (!stopping_ && playback_.speed > 0 && Clock::now() < dueAt()) playback_changed_.wait_until(lock, dueAt());
  last_due_ = playback_.speed > 0 ? dueAt() : Clock::now();
  last_timestamp_ = timestamp;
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
        }
        auto* recorded = dynamic_cast<RecordedSource*>(&source_);
        if (!repeat || !recorded || recorded->frameCount() <= 0) break;
        recorded->seek(0);
        continue;
      }
      pace(frame.timestamp);
      if (!queue_.push(std::move(frame))) break;
      frame = Frame{};
      if (on_ready_) on_ready_();
    }
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
  }
  queue_.close();
  if (on_ready_) on_ready_();
}

}  // namespace opensf
