#pragma once
// A bounded, thread-safe queue of frames between one producer and one
// consumer. Either side can close it; pop() then drains what is left.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

#include "core/camera/frame.h"

namespace opensf {

class FrameQueue {
 public:
  enum class WhenFull { Block, DropOldest };

  FrameQueue(std::size_t capacity, WhenFull when_full) : capacity_(capacity), when_full_(when_full) {}

  // Returns false when the queue is closed (the frame is not queued).
  bool push(Frame frame);
  // Queues the frame only if there is room now; never waits.
  bool tryPush(Frame& frame);
  // The next frame; std::nullopt when closed and empty.
  std::optional<Frame> pop();
  // The next frame if one is queued now; never waits.
  std::optional<Frame> tryPop();
  // Waits at most `timeout` for a frame.
  std::optional<Frame> popFor(std::chrono::milliseconds timeout);
  void close();
  bool closed() const;
  std::size_t size() const;
  std::size_t capacity() const { return capacity_; }
  // Frames thrown away because the consumer was slower (DropOldest only).
  std::size_t dropped() const;

 private:
  const std::size_t capacity_;
  const WhenFull when_full_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Frame> frames_;
  std::size_t dropped_ = 0;
  bool closed_ = false;
};

}  // namespace opensf
