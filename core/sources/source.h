#pragma once
// One interface for every input: live devices and recorded sources.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/camera/frame.h"
#include "core/camera/intrinsics.h"

namespace opensf {

struct SourceInfo {
  std::string kind;         // "recording", "synthetic", "openni", "freenect", "oni"
  std::string name;         // the string it was opened by
  std::string description;  // one line for a person
  CameraIntrinsics intrinsics;
  double fps = 30.0;
  std::int64_t frame_count = -1;  // -1: live or unbounded
  bool has_color = false;
  bool has_truth = false;
  std::vector<std::string> notes;  // what a user should know (interrupted recording, defaults used)
};

class Source {
 public:
  virtual ~Source() = default;
  virtual const SourceInfo& info() const = 0;
  // Fills `frame` with the next frame; false when the stream has ended.
  // Throws Error when the frame cannot be read (names the file or device).
  virtual bool read(Frame& frame) = 0;
  // Recorded sources can seek; live ones cannot.
  virtual bool seekable() const { return false; }
};

// A source with a known number of frames that can be positioned.
class RecordedSource : public Source {
 public:
  bool seekable() const override { return true; }
  std::int64_t frameCount() const { return info().frame_count; }
  // The next read() returns frame `index` (0 <= index < frameCount()).
  virtual void seek(std::int64_t index) = 0;
  // The index the next read() returns.
  virtual std::int64_t position() const = 0;
  // Reads the frame `delta` away from the last one read (+1 next, -1
  // previous, -10 ten back); false, and nothing moves, when that frame is
  // outside the recording.
  bool step(std::int64_t delta, Frame& frame) {
    const std::int64_t target = position() - 1 + delta;
    if (target < 0 || target >= frameCount()) return false;
    seek(target);
    return read(frame);
  }

 protected:
  // Throws Error unless 0 <= index < frameCount(); for seek().
  void checkFrameIndex(std::int64_t index) const;
};

}  // namespace opensf
