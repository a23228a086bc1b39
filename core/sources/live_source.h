#pragma once
// Any source played as a live camera, for soak runs and fault tests:
//   live:SOURCE       endless (a recorded SOURCE starts again at its first
//                     frame), delivered at SOURCE's frame rate with running
//                     indices and timestamps, not seekable, no frame count;
//   unplug:N:SOURCE   the same camera unplugged after N frames: the next
//                     read() throws the Error a device that disappears
//                     mid-stream gives.
// Whatever reads a live source (the capture thread, recording, the tracking
// session) must keep up or count what it drops, and end cleanly on an unplug.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/sources/source.h"

namespace opensf {

class LiveSource final : public Source {
 public:
  // `unplug_after` < 0: never unplugged.
  LiveSource(std::unique_ptr<Source> inner, const std::string& name, std::int64_t unplug_after = -1);
  const SourceInfo& info() const override { return info_; }
  bool read(Frame& frame) override;

 private:
  std::unique_ptr<Source> inner_;
  std::int64_t unplug_after_;
  std::int64_t delivered_ = 0;
  std::optional<std::chrono::steady_clock::time_point> start_;
  SourceInfo info_;
};

}  // namespace opensf
