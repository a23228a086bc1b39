// The recording format: bit-exact round trip, interrupted recordings, and a
// specific message for every way a folder can be wrong.
#include <csignal>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "core/io/depth_png.h"
#include "core/io/recording.h"
#include "core/sources/recording_source.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

namespace fs = std::filesystem;

Frame randomFrame(std::int64_t index, int width = 64, int height = 48) {
  Frame f;
  f.index = index;
  f.timestamp = static_cast<double>(index) / 30.0;
  f.depth.create(height, width);
  std::mt19937 rng(static_cast<unsigned>(index) + 7u);
  std::uniform_int_distribution<int> value(0, 65535);
  for (auto& d : f.depth) d = static_cast<std::uint16_t>(value(rng));
  return f;
}

RecordingHeader header(int width = 64, int height = 48) {
  return {"test", CameraIntrinsics::kinectV1(width, height), 30.0, nullptr};
}

std::string openError(const fs::path& folder) {
  try {
    openRecording(folder);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

#define EXPECT_MENTIONS(message, text) \
  EXPECT_NE((message).find(text), std::string::npos) << "message: " << (message)

TEST(Recording, RoundTripIsBitExact) {
  test::TempDir dir;
  {
    RecordingWriter writer(dir / "rec", header());
    for (int i = 0; i < 5; ++i) writer.write(randomFrame(i));
  }
  RecordingSource source(dir / "rec");
  EXPECT_EQ(source.info().frame_count, 5);
  EXPECT_TRUE(source.info().notes.empty());
  Frame frame;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(source.read(frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_DOUBLE_EQ(frame.timestamp, i / 30.0);
    EXPECT_EQ(cv::norm(frame.depth, randomFrame(i).depth, cv::NORM_INF), 0.0) << "frame " << i;
  }
  EXPECT_FALSE(source.read(frame));
  source.seek(3);
  ASSERT_TRUE(source.read(frame));
  EXPECT_EQ(cv::norm(frame.depth, randomFrame(3).depth, cv::NORM_INF), 0.0);
  EXPECT_THROW(source.seek(5), Error);
  EXPECT_THROW(source.seek(-1), Error);
  // Stepping both ways from frame 3 (the last one read).
  ASSERT_TRUE(source.step(-1, frame));
  EXPECT_EQ(frame.index, 2);
  ASSERT_TRUE(source.step(+2, frame));
  EXPECT_EQ(frame.index, 4);
  EXPECT_FALSE(source.step(+1, frame)) << "past the end";
  EXPECT_FALSE(source.step(-10, frame)) << "before the start";
  EXPECT_EQ(source.position(), 5) << "a refused step moves nothing";
}

TEST(Recording, KeepsGroundTruthColourAndPreset) {
  test::TempDir dir;
  RecordingHeader h = header();
  h.preset = {{"params", {{"segmentation.threshold", 0.2}}}};
  {
    RecordingWriter writer(dir / "rec", h);
    Frame f = randomFrame(0);
    f.color = cv::Mat3b(48, 64, cv::Vec3b(10, 20, 30));
    f.truth.emplace();
    f.truth->joints.push_back({"head", {0.1f, -0.5f, 2.0f}, {33.f, 12.f}, true});
    f.truth->joints.push_back({"left_hand", {0.4f, 0.1f, 2.1f}, {50.f, 30.f}, false});
    f.truth->person_mask = cv::Mat1b(48, 64, std::uint8_t{0});
    f.truth->person_mask(cv::Rect(10, 10, 5, 5)).setTo(255);
    writer.write(f);
  }
  const auto rec = openRecording(dir / "rec");
  EXPECT_TRUE(rec.hasTruth());
  EXPECT_TRUE(rec.hasColor());
  EXPECT_DOUBLE_EQ(rec.header.preset["params"]["segmentation.threshold"].get<double>(), 0.2);
  const Frame f = loadRecordedFrame(rec, 0);
  ASSERT_TRUE(f.truth);
  ASSERT_EQ(f.truth->joints.size(), 2u);
  EXPECT_EQ(f.truth->joints[1].name, "left_hand");
  EXPECT_FLOAT_EQ(f.truth->joints[1].position.z(), 2.1f);
  EXPECT_FALSE(f.truth->joints[1].visible);
  EXPECT_EQ(cv::countNonZero(f.truth->person_mask), 25);
  EXPECT_EQ(f.color(0, 0), cv::Vec3b(10, 20, 30));
}

TEST(Recording, RefusesToOverwriteARecording) {
  test::TempDir dir;
  { RecordingWriter writer(dir / "rec", header()); writer.write(randomFrame(0)); }
  EXPECT_THROW(RecordingWriter(dir / "rec", header()), Error);
}

TEST(Recording, RejectsAFrameOfTheWrongSize) {
  test::TempDir dir;
  RecordingWriter writer(dir / "rec", header());
  EXPECT_THROW(writer.write(randomFrame(0, 32, 24)), Error);
}

// A writer killed with SIGKILL at an arbitrary moment leaves a folder that
// reads up to its last complete frame.
TEST(Recording, KilledMidRecordingStaysReadable) {
  test::TempDir dir;
  const fs::path folder = dir / "rec";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RecordingWriter writer(folder, header(320, 240));
    for (std::int64_t i = 0;; ++i) writer.write(randomFrame(i, 320, 240));
  }
  // Wait until a few frames are down, then kill without warning.
  for (int tries = 0; tries < 2000; ++tries) {
    std::ifstream lines(folder / kRecordingFramesFile);
    const auto count = std::count(std::istreambuf_iterator<char>(lines), {}, '\n');
    if (count >= 3) break;
    usleep(5000);
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));

  RecordingSource source(folder);
  ASSERT_GE(source.info().frame_count, 3);
  bool said_interrupted = false;
  for (const auto& note : source.info().notes) said_interrupted |= note.find("interrupted") != std::string::npos;
  EXPECT_TRUE(said_interrupted);
  Frame frame;
  for (std::int64_t i = 0; i < source.info().frame_count; ++i) {
    ASSERT_TRUE(source.read(frame));
    EXPECT_EQ(cv::norm(frame.depth, randomFrame(i, 320, 240).depth, cv::NORM_INF), 0.0) << "frame " << i;
  }
}

TEST(Recording, PlainFolderOfPngsIsARecording) {
  test::TempDir dir;
  // Natural order: frame_2 before frame_10.
  for (int i : {10, 2, 1}) writeDepthPng(dir / ("frame_" + std::to_string(i) + ".png"), randomFrame(i).depth);
  RecordingSource source(dir.path());
  ASSERT_EQ(source.info().frame_count, 3);
  EXPECT_EQ(source.info().intrinsics, CameraIntrinsics::kinectV1(64, 48));
  EXPECT_DOUBLE_EQ(source.info().fps, 30.0);
  Frame frame;
  for (int expected : {1, 2, 10}) {
    ASSERT_TRUE(source.read(frame));
    EXPECT_EQ(cv::norm(frame.depth, randomFrame(expected).depth, cv::NORM_INF), 0.0);
  }
  EXPECT_DOUBLE_EQ(frame.timestamp, 2 / 30.0);
}

TEST(RecordingErrors, MissingFolderAndNoFrames) {
  test::TempDir dir;
  EXPECT_MENTIONS(openError(dir / "nope"), "does not exist");
  EXPECT_MENTIONS(openError(dir.path()), "holds no frames");
  std::ofstream(dir / "notes.txt") << "hello";
  EXPECT_MENTIONS(openError(dir.path()), "holds no frames");
}

TEST(RecordingErrors, EightBitAndColourPngs) {
  test::TempDir dir;
  cv::imwrite((dir / "a.png").string(), cv::Mat1b(48, 64, std::uint8_t{100}));
  const std::string eight = openError(dir.path());
  EXPECT_MENTIONS(eight, "a.png");
  EXPECT_MENTIONS(eight, "8-bit");
  fs::remove(dir / "a.png");
  cv::imwrite((dir / "b.png").string(), cv::Mat3w(48, 64, cv::Vec3w(1, 2, 3)));
  const std::string colour = openError(dir.path());
  EXPECT_MENTIONS(colour, "b.png");
  EXPECT_MENTIONS(colour, "colour");
}

TEST(RecordingErrors, SizeChangingMidSequence) {
  test::TempDir dir;
  writeDepthPng(dir / "f1.png", randomFrame(1).depth);
  writeDepthPng(dir / "f2.png", randomFrame(2, 32, 24).depth);
  const std::string message = openError(dir.path());
  EXPECT_MENTIONS(message, "f2.png");
  EXPECT_MENTIONS(message, "32x24");
  EXPECT_MENTIONS(message, "64x48");
}

TEST(RecordingErrors, CorruptPngNamesTheFile) {
  test::TempDir dir;
  writeDepthPng(dir / "f1.png", randomFrame(1).depth);
  // A valid header followed by garbage: found when the frame is decoded.
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", randomFrame(2).depth, bytes);
  for (std::size_t i = 40; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 31);
  std::ofstream(dir / "f2.png", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                       static_cast<std::streamsize>(bytes.size()));
  RecordingSource source(dir.path());
  Frame frame;
  ASSERT_TRUE(source.read(frame));
  try {
    source.read(frame);
    FAIL() << "a corrupt PNG was decoded";
  } catch (const Error& e) {
    EXPECT_MENTIONS(std::string(e.what()), "f2.png");
    EXPECT_MENTIONS(std::string(e.what()), "corrupt");
  }
  // Not a PNG at all (found when the folder is opened).
  std::ofstream(dir / "f3.png") << "hello";
  EXPECT_MENTIONS(openError(dir.path()), "f3.png");
}

TEST(RecordingErrors, GapInAMetadataRecording) {
  test::TempDir dir;
  { RecordingWriter w(dir / "rec", header()); for (int i = 0; i < 3; ++i) w.write(randomFrame(i)); }
  fs::remove(dir / "rec" / "depth_000001.png");
  const std::string message = openError(dir / "rec");
  EXPECT_MENTIONS(message, "frame 1");
  EXPECT_MENTIONS(message, "depth_000001.png");
}

TEST(RecordingErrors, BadMetadataNamesTheField) {
  const fs::path folder = "rec";
  const std::string good_frames = R"({"timestamp": 0.0, "depth": "depth_000000.png"})" "\n";
  const std::string intr = R"("intrinsics": {"width": 64, "height": 48, "fx": 1, "fy": 1, "cx": 1, "cy": 1})";
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"{", good_frames, "not valid JSON"},
      {R"({"version": 1})", good_frames, "'format'"},
      {R"({"format": "opensf-recording", "version": 7, "complete": false, )" + intr + "}", good_frames, "'version'"},
      {R"({"format": "opensf-recording", "version": 1, "complete": false})", good_frames, "'intrinsics'"},
      {R"({"format": "opensf-recording", "version": 1, "complete": false, "intrinsics": {"width": 64}})", good_frames,
       "'height'"},
      {R"({"format": "opensf-recording", "version": 1, "complete": "yes", )" + intr + "}", good_frames, "'complete'"},
      {R"({"format": "opensf-recording", "version": 1, "complete": true, )" + intr + "}", good_frames, "'frame_count'"},
      {R"({"format": "opensf-recording", "version": 1, "complete": true, "frame_count": 2, )" + intr + "}", good_frames,
       "'frame_count'"},
      {R"({"format": "opensf-recording", "version": 1, "complete": false, )" + intr + "}",
       R"({"timestamp": "soon", "depth": "d.png"})" "\n", "'timestamp'"},
      {R"({"format": "opensf-recording", "version": 1, "complete": false, )" + intr + "}",
       R"({"timestamp": 0, "depth": "../../etc/passwd"})" "\n", "'depth'"},
      {R"({"format": "opensf-recording", "version": 1, "complete": false, )" + intr + "}",
       R"({"timestamp": 0, "depth": "d.png", "joints": [{"name": "head", "position": [1, 2]}]})" "\n", "'position'"},
      {R"({"format": "opensf-recording", "version": 1, "complete": false, )" + intr + "}", "{oops\n", "line 1"},
  };
  for (const auto& [header_json, frames, expected] : cases) {
    SCOPED_TRACE(header_json + " | " + frames);
    try {
      parseRecordingMetadata(header_json, frames, folder);
      FAIL() << "accepted bad metadata";
    } catch (const Error& e) {
      EXPECT_MENTIONS(std::string(e.what()), expected);
    }
  }
}

TEST(RealFrames, SkeltrackFramesLoadAsARecording) {
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  RecordingSource source(dir);
  ASSERT_EQ(source.info().frame_count, 6);
  EXPECT_EQ(source.info().intrinsics, CameraIntrinsics::kinectV1());
  Frame frame;
  while (source.read(frame)) {
    EXPECT_EQ(frame.depth.size(), cv::Size(640, 480));
    // A person at Kinect range: tens of thousands of readings between 0.5 and 4.5 m.
    cv::Mat1b valid = frame.depth > 0;
    EXPECT_GT(cv::countNonZero(valid), 20000);
    double lo = 0, hi = 0;
    cv::minMaxLoc(frame.depth, &lo, &hi, nullptr, nullptr, valid);
    EXPECT_GT(lo, 400);
    EXPECT_LT(hi, 5000);
  }
}

TEST(RealFrames, ItopFrameLoadsAsOneFrame) {
  OPENSF_REQUIRE_REAL_DATA(dir, "itop");
  RecordingSource source(dir / "itop-walk.png");
  EXPECT_EQ(source.info().frame_count, 1);
  EXPECT_EQ(source.info().intrinsics.width, 320);
}

}  // namespace
}  // namespace opensf
