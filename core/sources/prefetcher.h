#pragma once
// The manual's Input prefetch: a capture thread reads the next frames while
// the pipeline works on the current one. Recorded sources are paced by their
// own timestamps (playback.speed, <= 0 as fast as possible), repeat and
// pause; a live source is never paced and never blocks: when the consumer is
// slower than the camera the oldest queued frame is dropped and counted.
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "core/sources/frame_queue.h"
#include "core/sources/playback_params.h"
#include "core/sources/source.h"

namespace opensf {

class Prefetcher {
 public:
  // `source` must outlive the prefetcher; the capture thread starts at once.
  Prefetcher(Source& source, PlaybackParams playback, std::size_t queue_size = 4);
  ~Prefetcher();
  Prefetcher(const Prefetcher&) = delete;
  Prefetcher& operator=(const Prefetcher&) = delete;

  // The next frame, waiting for it; std::nullopt at the end of the stream.
  // Rethrows the source's Error (after the frames read before it).
  std::optional<Frame> next();
  void setPlayback(const PlaybackParams& playback);
  // Frames a live source produced that the consumer never saw.
  std::size_t dropped() const { return queue_.dropped(); }
  void stop();

 private:
  void run();
  void waitWhilePaused();
  void pace(double timestamp);

  Source& source_;
  FrameQueue queue_;
  mutable std::mutex mutex_;
  std::condition_variable playback_changed_;
  PlaybackParams playback_;
  bool stopping_ = false;
  std::exception_ptr error_;
  // Pacing reference: the wall time at which a frame with pace_timestamp_ was due.
  std::optional<std::chrono::steady_clock::time_point> pace_start_;
  double pace_timestamp_ = 0;
  double pace_speed_ = 0;
  std::thread thread_;
};

}  // namespace opensf
