// The recording metadata reader (recording.json + frames.jsonl). The input is
// the header text, a NUL byte, then the frame lines; without a NUL it is all
// header. A bad input may only ever throw opensf::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/recording.h"
#include "core/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  const std::string_view header = input.substr(0, nul);
  const std::string_view frames = nul == std::string_view::npos ? std::string_view() : input.substr(nul + 1);
  try {
    const opensf::RecordingIndex rec = opensf::parseRecordingMetadata(header, frames, "fuzz");
    (void)rec.hasColor();
    (void)rec.hasTruth();
  } catch (const opensf::Error&) {
    // A clear message is the expected outcome for a bad file.
  }
  return 0;
}
