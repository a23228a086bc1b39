#pragma once
// The manual's Input prefetch: a capture thread reads the next frames while
// the pipeline works on the current one. Recorded sources are paced by their
// own timestamps (playback.speed, <= 0 as fast as possible), repeat and
// pause; a live source is never paced and never blocks: when the consumer is
// slower than the camera the oldest queued frame is dropped and counted.
// The CLI reads through it with next(); the workbench's TrackingSession with
// tryNext(), woken by `on_ready`, so its thread never waits on the source.
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "core/sources/frame_queue.h"
#include "core/sources/playback_params.h"
#include "core/sources/source.h"

namespace opensf {

class Prefetcher {
 public:
  // Called on the capture thread after a frame is queued and when the stream
  // ends (or fails); must not block.
  using ReadyCallback = std::function<void()>;

  // `source` must outlive the prefetcher; the capture thread starts at once
  // and reads from the source's current position. `paced_after`: the
  // timestamp of the frame on show before the first one read, so that the
  // first frame is paced like the rest (a resume); none: the first frame at once.
  Prefetcher(Source& source, PlaybackParams playback, std::size_t queue_size = 4, ReadyCallback on_ready = {},
             std::optional<double> paced_after = std::nullopt);
  ~Prefetcher();
  Prefetcher(const Prefetcher&) = delete;
  Prefetcher& operator=(const Prefetcher&) = delete;

  // The next frame, waiting for it; std::nullopt at the end of the stream.
  // Rethrows the source's Error (after the frames read before it).
  std::optional<Frame> next();
  // As next(), but waits at most `timeout` (std::nullopt also on timeout).
  std::optional<Frame> nextFor(std::chrono::milliseconds timeout);
  // The next frame if one is queued; never waits. Rethrows the source's
  // Error once the frames before it are taken.
  std::optional<Frame> tryNext();
  // A frame is queued, or the stream has ended: tryNext() has an answer.
  bool ready() const { return queue_.size() > 0 || queue_.closed(); }
  // The stream has ended (or failed) and every frame read was taken.
  bool finished() const { return queue_.closed() && queue_.size() == 0; }
  void setPlayback(const PlaybackParams& playback);
  // Frames a live source produced that the consumer never saw.
  std::size_t dropped() const { return queue_.dropped(); }
  void stop();

 private:
  using Clock = std::chrono::steady_clock;

  void run();
  void waitWhilePaused();
  void pace(double timestamp);
  void rethrowError();

  Source& source_;
  FrameQueue queue_;
  ReadyCallback on_ready_;
  mutable std::mutex mutex_;
  std::condition_variable playback_changed_;
  PlaybackParams playback_;
  bool stopping_ = false;
  std::exception_ptr error_;
  // Pacing: when the last frame was due and its timestamp; none: the next
  // frame is due at once (the first one, after a pause).
  std::optional<Clock::time_point> last_due_;
  double last_timestamp_ = 0;
  std::thread thread_;  // last: starts after everything above exists
};

}  // namespace opensf
