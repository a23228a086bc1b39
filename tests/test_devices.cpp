// Live devices without a camera: OpenNI2's Dummy device, and libfreenect's
// fakenect replay library (the ctest entry devices.fakenect loads it with
// LD_LIBRARY_PATH). Built as its own binary: the device libraries keep
// process-wide state.
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <libfreenect.h>

#include "core/io/background_recorder.h"
#include "core/params/preset.h"
#include "core/session/tracking_session.h"
#include "core/sources/freenect_source.h"
#include "core/sources/openni_source.h"
#include "core/sources/prefetcher.h"
#include "core/sources/recording_source.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(OpenNIDummy, StreamsDepthFromTheLivePath) {
  auto source = openSource("openni:Dummy");
  EXPECT_EQ(source->info().kind, "openni");
  EXPECT_FALSE(source->seekable());
  EXPECT_EQ(source->info().intrinsics.width, 320);
  Frame frame;
  std::int64_t last = -1;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(source->read(frame));
    EXPECT_EQ(frame.depth.size(), cv::Size(320, 240));
    EXPECT_GT(cv::countNonZero(frame.depth), 0);
    EXPECT_GT(frame.index, last);
    last = frame.index;
  }
}

TEST(OpenNIDummy, RecordsToOniWhileStreaming) {
  test::TempDir dir;
  const auto file = dir / "session.oni";
  {
    OpenNIDeviceSource source("Dummy", OpenNIParams{});
    source.startOniRecording(file);
    EXPECT_TRUE(source.isRecordingOni());
    Frame frame;
    for (int i = 0; i < 8; ++i) ASSERT_TRUE(source.read(frame));
    source.stopOniRecording();
    EXPECT_FALSE(source.isRecordingOni());
    EXPECT_NE(errorOf([&] { source.startOniRecording(file); }).find("exists"), std::string::npos);
  }
  ASSERT_TRUE(std::filesystem::exists(file));
  // OpenNI2's file device opens the recording and counts its frames. Reading
  // and seeking it are not tested here: Debian's libOniFile (2.2.0.33)
  // delivers no frames from a Dummy-device recording and crashes on seek
  // (docs/inputs.md); that part waits for a recording from a real device.
  OniFileSource played(file);
  EXPECT_GE(played.info().frame_count, 5);
  EXPECT_LE(played.info().frame_count, 8);
  EXPECT_EQ(played.info().intrinsics.width, 320);
  EXPECT_THROW(played.seek(played.info().frame_count), Error);
}

TEST(OpenNIDummy, RecordsAnyLiveSessionIntoTheProjectFormat) {
  test::TempDir dir;
  auto source = openSource("openni:Dummy");
  {
    BackgroundRecorder recorder(dir / "rec", {source->info().name, source->info().intrinsics, source->info().fps, nullptr});
    Prefetcher prefetcher(*source, PlaybackParams{});
    for (int i = 0; i < 6; ++i) recorder.record(*prefetcher.next());
    const auto stats = recorder.stop();
    EXPECT_EQ(stats.written, 6);
  }
  RecordingSource recording(dir / "rec");
  EXPECT_EQ(recording.info().frame_count, 6);
  EXPECT_EQ(recording.info().intrinsics, source->info().intrinsics);
}

// The workbench's recorder: the .oni target is offered for an OpenNI2 device
// only; recording N frames through the session writes a non-empty .oni and
// the preset in use beside it. Playback of the file is not checked (see
// RecordsToOniWhileStreaming: libOniFile plays no frames of a Dummy recording).
TEST(OpenNIDummy, TheSessionRecordsOniFromAnOpenNIDeviceWithItsPreset) {
  using namespace std::chrono_literals;
  test::TempDir dir;
  ParamSet params;
  params.playback.pause = true;
  params.segmentation.threshold = 0.2;  // not the default: the preset must carry it
  TrackingSession session(params);
  const auto run = [&](SessionCommand command) {
    EXPECT_TRUE(session.waitFor(session.post(std::move(command)), 20s));
    return session.status();
  };

  SessionStatus status = run(command::Open{"synthetic"});
  EXPECT_FALSE(status.can_record_oni);
  status = run(command::StartRecording{dir / "synthetic.oni"});
  EXPECT_FALSE(status.recording);
  EXPECT_NE(status.error.find("not one; record to a folder"), std::string::npos) << status.error;
  EXPECT_FALSE(std::filesystem::exists(dir / "synthetic.oni.preset.json"));

  status = run(command::Open{"openni:Dummy"});
  ASSERT_TRUE(status.error.empty() || status.source_kind == "openni") << status.error;
  EXPECT_EQ(status.source_kind, "openni");
  EXPECT_TRUE(status.can_record_oni);
  const auto file = dir / "takes" / "dummy.oni";
  status = run(command::StartRecording{file});
  ASSERT_TRUE(status.recording) << status.error;
  EXPECT_TRUE(status.recording_oni);
  constexpr int kFrames = 10;
  status = run(command::Step{kFrames});
  EXPECT_EQ(status.recording_written, kFrames);
  status = run(command::StopRecording{});
  EXPECT_FALSE(status.recording);
  EXPECT_EQ(status.recording_folder, file.string());

  ASSERT_TRUE(std::filesystem::exists(file));
  EXPECT_GT(std::filesystem::file_size(file), 1000u);
  const auto preset = dir / "takes" / "dummy.oni.preset.json";
  ASSERT_TRUE(std::filesystem::exists(preset));
  ParamSet loaded;
  loadPreset(preset, loaded);
  EXPECT_DOUBLE_EQ(loaded.segmentation.threshold, 0.2);

  // A second take to the same file is refused before anything is written.
  status = run(command::StartRecording{file});
  EXPECT_FALSE(status.recording);
  EXPECT_NE(status.error.find("exists"), std::string::npos) << status.error;
}

TEST(OpenNIBadInput, EachGivesOneClearMessage) {
  test::TempDir dir;
  EXPECT_NE(errorOf([&] { openSource((dir / "missing.oni").string()); }).find("does not exist"), std::string::npos);
  std::ofstream(dir / "text.oni") << "not a recording";
  EXPECT_NE(errorOf([&] { openSource((dir / "text.oni").string()); }).find("not an OpenNI recording"),
            std::string::npos);
  std::ofstream(dir / "truncated.oni") << "NI10";
  EXPECT_NE(errorOf([&] { openSource((dir / "truncated.oni").string()); }).find("truncated.oni"), std::string::npos);
  const std::string index = errorOf([] { openSource("openni:7"); });
  EXPECT_TRUE(index.find("out of range") != std::string::npos || index.find("no OpenNI2 device") != std::string::npos)
      << index;
  EXPECT_NE(errorOf([] { openSource("openni:NoSuchUri"); }).find("cannot be opened"), std::string::npos);
}

bool fakenectLoaded() {
  Dl_info info{};
  return dladdr(reinterpret_cast<void*>(&freenect_init), &info) && info.dli_fname &&
         std::string(info.dli_fname).find("fakenect") != std::string::npos;
}

// A dump in fakenect's format: INDEX.txt naming d-<time>-<timestamp>.pgm files,
// each a one-line PGM header followed by 640x480 raw 11-bit disparities.
void writeFakenectDump(const std::filesystem::path& dir, int frames) {
  std::filesystem::create_directories(dir);
  std::ofstream index(dir / "INDEX.txt");
  for (int i = 0; i < frames; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "d-%.6f-%u.pgm", 1.0 + i * 0.05, 1000u + static_cast<unsigned>(i));
    std::ofstream pgm(dir / name, std::ios::binary);
    pgm << "P5 640 480 65535\n";
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 640; ++u) {
        // A ramp of disparities, a hole (2047 = no reading), and the frame number.
        std::uint16_t raw = static_cast<std::uint16_t>(500 + u + i);
        if (v < 10) raw = 2047;
        pgm.write(reinterpret_cast<const char*>(&raw), 2);
      }
    index << name << "\n";
  }
}

TEST(Fakenect, FramesComeThroughTheFreenectSourceUnchanged) {
  if (!fakenectLoaded()) GTEST_SKIP() << "runs under ctest's devices.fakenect entry (LD_LIBRARY_PATH=.../fakenect)";
  test::TempDir dir;
  writeFakenectDump(dir / "dump", 3);
  setenv("FAKENECT_PATH", (dir / "dump").c_str(), 1);
  FreenectParams params;
  EXPECT_NE(errorOf([&] { FreenectSource(0, params); }).find("raw11"), std::string::npos)
      << "fakenect 0.5 replays raw dumps only; asking for mm must say so, not abort";
  params.depth_format = "raw11";
  FreenectSource source(0, params);
  EXPECT_EQ(source.info().intrinsics, CameraIntrinsics::kinectV1());
  Frame frame;
  std::vector<cv::Mat1w> seen;
  BackgroundRecorder recorder(dir / "rec", {source.info().name, source.info().intrinsics, 30.0, nullptr});
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source.read(frame));
    recorder.record(frame);
    seen.push_back(frame.depth.clone());
    ASSERT_EQ(frame.depth.size(), cv::Size(640, 480));
    EXPECT_EQ(frame.depth(5, 100), 0) << "no reading stays no reading";
    for (int u : {0, 100, 320, 639})
      EXPECT_EQ(frame.depth(200, u), FreenectSource::rawToMillimetres(static_cast<std::uint16_t>(500 + u + frame.index)))
          << "u=" << u << " frame " << frame.index;
  }
  unsetenv("FAKENECT_PATH");
  // And recorded into the project's format bit for bit.
  EXPECT_EQ(recorder.stop().written, 3);
  RecordingSource recording(dir / "rec");
  for (const auto& expected : seen) {
    ASSERT_TRUE(recording.read(frame));
    EXPECT_EQ(cv::norm(frame.depth, expected, cv::NORM_INF), 0.0);
  }
}

TEST(Freenect, DisparityConversionIsMonotonicInKinectRange) {
  EXPECT_EQ(FreenectSource::rawToMillimetres(2047), 0);
  std::uint16_t previous = 0;
  for (std::uint16_t raw = 300; raw < 1050; ++raw) {
    const auto mm = FreenectSource::rawToMillimetres(raw);
    if (mm == 0) continue;
    EXPECT_GE(mm, previous);
    previous = mm;
  }
  // Cross-check against the other published fit, 1 / (3.3309495161 - 0.0030711016 raw):
  // two independent calibrations of the same sensor agree within a few percent.
  for (std::uint16_t raw : {500, 700, 850, 950}) {
    const double other_mm = 1000.0 / (3.3309495161 - 0.0030711016 * raw);
    EXPECT_NEAR(FreenectSource::rawToMillimetres(raw), other_mm, 0.06 * other_mm) << "raw " << raw;
  }
}

TEST(FreenectNoDevice, SaysSoClearly) {
  if (fakenectLoaded()) GTEST_SKIP() << "fakenect always reports one device";
  const std::string message = errorOf([] { openSource("freenect:0"); });
  EXPECT_TRUE(message.find("no Kinect v1 found") != std::string::npos ||
              message.find("out of range") != std::string::npos || message.find("cannot open") != std::string::npos)
      << message;
  EXPECT_NE(errorOf([] { openSource("freenect:abc"); }).find("must be a number"), std::string::npos);
}

}  // namespace
}  // namespace opensf
