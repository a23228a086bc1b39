#pragma once
// Recording on a writer thread (the manual's startCapture/stopCapture), so
// recording never stalls tracking. When the disk cannot keep up, frames are
// dropped from the recording and counted, never silently; a write error
// (disk full) stops the recording and keeps every frame written before it.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

#include "core/io/recording.h"
#include "core/sources/frame_queue.h"

namespace opensf {

class BackgroundRecorder {
 public:
  struct Stats {
    std::int64_t offered = 0;  // frames given to record()
    std::int64_t written = 0;
    std::int64_t dropped = 0;  // offered but not written (writer behind, or stopped by an error)
    std::string error;         // why the recording stopped early; empty when it did not
  };

  // Opens the folder at once (throws Error like RecordingWriter).
  BackgroundRecorder(const std::filesystem::path& folder, RecordingHeader header, std::size_t queue_size = 32);
  ~BackgroundRecorder();
  BackgroundRecorder(const BackgroundRecorder&) = delete;
  BackgroundRecorder& operator=(const BackgroundRecorder&) = delete;

  // Queues a copy of the frame; never blocks (a live source: a frame the
  // writer has no room for is dropped and counted).
  void record(const Frame& frame);
  // Queues a copy, waiting for room: for recorded sources, where the reader
  // can wait for the disk and every frame must arrive.
  void recordWaiting(const Frame& frame);
  // Writes what is queued, closes the recording and returns the final counts.
  Stats stop();
  Stats stats() const;
  const std::filesystem::path& folder() const { return writer_.folder(); }

 private:
  void run();
  RecordingWriter writer_;
  FrameQueue queue_;
  mutable std::mutex mutex_;
  Stats stats_;
  std::thread thread_;
};

}  // namespace opensf
