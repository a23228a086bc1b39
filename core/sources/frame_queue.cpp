#include "core/sources/frame_queue.h"

namespace opensf {

bool FrameQueue::push(Frame frame) {
  std::unique_lock lock(mutex_);
  if (when_full_ == WhenFull::Block)
    changed_.wait(lock, [&] { return closed_ || frames_.size() < capacity_; });
  if (closed_) return false;
  if (frames_.size() >= capacity_) {
    frames_.pop_front();
    ++dropped_;
  }
  frames_.push_back(std::move(frame));
  changed_.notify_all();
  return true;
}

bool FrameQueue::tryPush(Frame& frame) {
  std::lock_guard lock(mutex_);
  if (closed_ || frames_.size() >= capacity_) return false;
  frames_.push_back(std::move(frame));
  changed_.notify_all();
  return true;
}

std::optional<Frame> FrameQueue::pop() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return closed_ || !frames_.empty(); });
  if (frames_.empty()) return std::nullopt;
  Frame frame = std::move(frames_.front());
  frames_.pop_front();
  changed_.notify_all();
  return frame;
}

std::optional<Frame> FrameQueue::tryPop() {
  std::lock_guard lock(mutex_);
  if (frames_.empty()) return std::nullopt;
  Frame frame = std::move(frames_.front());
  frames_.pop_front();
  changed_.notify_all();
  return frame;
}

std::optional<Frame> FrameQueue::popFor(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || !frames_.empty(); });
  if (frames_.empty()) return std::nullopt;
  Frame frame = std::move(frames_.front());
  frames_.pop_front();
  changed_.notify_all();
  return frame;
}

void FrameQueue::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  changed_.notify_all();
}

bool FrameQueue::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

std::size_t FrameQueue::size() const {
  std::lock_guard lock(mutex_);
  return frames_.size();
}

std::size_t FrameQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace opensf
