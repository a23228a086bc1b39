#include "core/sources/recording_source.h"


namespace opensf {

RecordingSource::RecordingSource(const std::filesystem::path& folder)
    : recording_(openRecording(folder)) {
  info_.kind = "recording";
  info_.name = folder.string();
  info_.description = recording_.has_metadata
                          ? "recording of " + (recording_.header.source.empty() ? std::string("unknown source")
                                                                              : recording_.header.source)
                          : recording_.header.source + ", no metadata";
  info_.intrinsics = recording_.header.intrinsics;
  info_.fps = recording_.header.fps;
  info_.frame_count = static_cast<std::int64_t>(recording_.frames.size());
  info_.has_color = recording_.hasColor();
  info_.has_truth = recording_.hasTruth();
  info_.notes = recording_.notes;
}

bool RecordingSource::read(Frame& frame) {
  if (position_ >= info_.frame_count) return false;
  frame = loadRecordedFrame(recording_, position_);
  ++position_;
  return true;
}

void RecordingSource::seek(std::int64_t index) {
  checkFrameIndex(index);
  position_ = index;
}

}  // namespace opensf
