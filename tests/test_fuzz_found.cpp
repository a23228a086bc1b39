// Regression tests for what the fuzzers (tests/fuzz, ./dev fuzz) found; the
// inputs themselves stay in tests/fuzz/corpus/<target>/crash-*.
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "core/io/recording.h"
#include "core/params/preset.h"
#include "core/synthetic/motion_clip.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not an opensf::Error: ") + e.what();
  }
  return "(no error)";
}

// nlohmann::json throws out_of_range, not parse_error, for a number too large
// for a double (1E999): it escaped as "unexpected error" instead of naming the file.
TEST(FuzzFound, APresetWithANumberTooLargeIsAClearError) {
  ParamSet params;
  EXPECT_NE(errorOf([&] { applyPresetText(R"({"format": 1E999})", params, "preset p.json"); })
                .find("preset p.json is not valid JSON"),
            std::string::npos);
  test::TempDir dir("fuzzfound");
  std::ofstream(dir / "big.json") << R"({"params": {"segmentation.threshold": 1e400}})";
  const std::string message = errorOf([&] { loadPreset(dir / "big.json", params); });
  EXPECT_NE(message.find((dir / "big.json").string()), std::string::npos) << message;
  EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
}

TEST(FuzzFound, RecordingMetadataWithANumberTooLargeIsAClearError) {
  const std::string header =
      R"({"format": "opensf-recording", "version": 1, "complete": false,
          "intrinsics": {"width": 32, "height": 24, "fx": 28.8, "fy": 28.8, "cx": 15.5, "cy": 11.5}})";
  std::string message = errorOf([&] { parseRecordingMetadata(R"({"fps": 1E400})", "", "rec"); });
  EXPECT_NE(message.find("recording.json is not valid JSON"), std::string::npos) << message;
  message = errorOf([&] {
    parseRecordingMetadata(header, "{\"timestamp\": 0, \"depth\": \"d.png\", \"x\": 5E99999}\n", "rec");
  });
  EXPECT_NE(message.find("frames.jsonl line 1 is not valid JSON"), std::string::npos) << message;
}

TEST(FuzzFound, AMotionClipWithANumberTooLargeIsAClearError) {
  const std::string message = errorOf([] { parseMotionClip(R"({"fps": 1e999})", "clip.json"); });
  EXPECT_NE(message.find("motion clip clip.json: not valid JSON"), std::string::npos) << message;
}

}  // namespace
}  // namespace opensf
