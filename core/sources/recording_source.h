#pragma once
#include <filesystem>

#include "core/io/recording.h"
#include "core/sources/source.h"

namespace opensf {

// A recording folder (the project's format, or plain numbered 16-bit PNGs).
class RecordingSource final : public RecordedSource {
 public:
  explicit RecordingSource(const std::filesystem::path& folder);
  const SourceInfo& info() const override { return info_; }
  bool read(Frame& frame) override;
  void seek(std::int64_t index) override;
  std::int64_t position() const override { return position_; }
  const RecordingIndex& recording() const { return recording_; }

 private:
  RecordingIndex recording_;
  SourceInfo info_;
  std::int64_t position_ = 0;
};

}  // namespace opensf
