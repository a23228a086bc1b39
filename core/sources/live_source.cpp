#include "core/sources/live_source.h"

#include <thread>

#include "core/util/error.h"

namespace opensf {

LiveSource::LiveSource(std::unique_ptr<Source> inner, const std::string& name, std::int64_t unplug_after)
    : inner_(std::move(inner)), unplug_after_(unplug_after) {
  info_ = inner_->info();
  info_.kind = unplug_after < 0 ? "live" : "unplug";
  info_.name = name;
  info_.description = inner_->info().description + (unplug_after < 0 ? ", as an endless live camera"
                                                                      : ", as a live camera unplugged after " +
                                                                            std::to_string(unplug_after) + " frames");
  info_.frame_count = -1;
  if (info_.fps <= 0) info_.fps = 30.0;
}

bool LiveSource::read(Frame& frame) {
  if (unplug_after_ >= 0 && delivered_ >= unplug_after_)
    throw Error(info_.name + ": the device was unplugged after " + std::to_string(delivered_) +
                " frames (simulated)");
  // A camera delivers at its frame rate, whoever is reading (and however late).
  const auto now = std::chrono::steady_clock::now();
  if (!start_) start_ = now;
  const double seconds = static_cast<double>(delivered_) / info_.fps;
  std::this_thread::sleep_until(*start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                              std::chrono::duration<double>(seconds)));
  if (!inner_->read(frame)) {
    auto* recorded = inner_->seekable() ? static_cast<RecordedSource*>(inner_.get()) : nullptr;
    if (!recorded || recorded->frameCount() <= 0) return false;  // a live inner source ended
    recorded->seek(0);
    if (!recorded->read(frame)) return false;
  }
  frame.index = delivered_++;
  frame.timestamp = seconds;
  return true;
}

}  // namespace opensf
