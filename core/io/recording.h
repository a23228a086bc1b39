#pragma once
// The project's recording format (docs/recording-format.md): a folder of
// numbered 16-bit depth PNGs (mm), optional colour and person-mask PNGs,
// `recording.json` (header) and `frames.jsonl` (one line per complete frame).
// A plain folder of 16-bit PNGs with no metadata is a recording too.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/camera/frame.h"
#include "core/camera/intrinsics.h"

namespace opensf {

struct RecordingHeader {
  std::string source;             // what it was recorded from ("synthetic:demo", a device, ...)
  CameraIntrinsics intrinsics;
  double fps = 30.0;
  nlohmann::json preset;          // the parameters in use while recording (may be null)
};

struct RecordedFrame {
  std::int64_t source_index = 0;  // index of the frame in the source it was recorded from
  double timestamp = 0.0;         // seconds
  std::string depth_file;         // relative to the folder
  std::string color_file;         // empty when none
  std::string mask_file;          // ground-truth person mask, empty when none
  std::optional<std::vector<JointTruth>> joints;  // ground truth, when recorded
};

struct RecordingIndex {
  std::filesystem::path folder;
  RecordingHeader header;
  bool has_metadata = false;  // false: a plain folder of PNGs
  bool complete = true;       // false: recording.json says it was never closed
  std::vector<RecordedFrame> frames;
  std::vector<std::string> notes;  // things a user should know (e.g. interrupted)
  bool hasColor() const;
  bool hasTruth() const;
};

inline constexpr const char* kRecordingHeaderFile = "recording.json";
inline constexpr const char* kRecordingFramesFile = "frames.jsonl";

// Opens and checks a recording folder: every frame file present, 16-bit,
// one size. Throws Error naming the folder, file or field that is wrong.
RecordingIndex openRecording(const std::filesystem::path& folder);
// The header and frame lines as text (what openRecording reads from disk);
// throws Error naming the field. Exposed for tests and the fuzzer.
RecordingIndex parseRecordingMetadata(std::string_view header_json, std::string_view frames_jsonl,
                                      const std::filesystem::path& folder);
Frame loadRecordedFrame(const RecordingIndex& recording, std::int64_t index);

// Writes a recording frame by frame. Each frame's files are complete before
// its line is appended to frames.jsonl, so a killed process leaves a folder
// that reads up to its last complete frame.
class RecordingWriter {
 public:
  RecordingWriter(const std::filesystem::path& folder, RecordingHeader header);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  void write(const Frame& frame);
  // Marks the recording complete. Called by the destructor if not before.
  void close();
  std::int64_t framesWritten() const { return frames_written_; }
  const std::filesystem::path& folder() const { return folder_; }

 private:
  void writeHeader(bool complete);
  void writeFrame(const Frame& frame);
  std::filesystem::path folder_;
  RecordingHeader header_;
  std::FILE* frames_file_ = nullptr;
  std::int64_t frames_written_ = 0;
  bool has_color_ = false;
  bool has_truth_ = false;
  bool closed_ = false;
  bool failed_ = false;
};

}  // namespace opensf
