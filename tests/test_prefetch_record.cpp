// Prefetching, pacing, repeat and dropped-frame accounting; recording on a
// writer thread.
#include <chrono>
#include <csignal>
#include <thread>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/io/background_recorder.h"
#include "core/io/recording.h"
#include "core/sources/prefetcher.h"
#include "core/sources/recording_source.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

using namespace std::chrono_literals;

Frame numberedFrame(std::int64_t index) {
  Frame f;
  f.index = index;
  f.timestamp = static_cast<double>(index) / 30.0;
  f.depth = cv::Mat1w(24, 32, static_cast<std::uint16_t>(1000 + index));
  return f;
}

// A camera that produces a frame every `period`, never waiting for anyone.
class FakeCamera final : public Source {
 public:
  explicit FakeCamera(std::chrono::microseconds period, std::int64_t fail_at = -1)
      : period_(period), fail_at_(fail_at) {
    info_.kind = "fake";
    info_.name = "fake camera";
  }
  const SourceInfo& info() const override { return info_; }
  bool read(Frame& frame) override {
    std::this_thread::sleep_for(period_);
    if (next_ == fail_at_) throw Error("fake camera unplugged");
    frame = numberedFrame(next_++);
    return true;
  }

 private:
  SourceInfo info_;
  std::chrono::microseconds period_;
  std::int64_t fail_at_;
  std::int64_t next_ = 0;
};

std::filesystem::path makeRecording(const test::TempDir& dir, int frames) {
  const auto folder = dir / "rec";
  RecordingWriter writer(folder, {"test", CameraIntrinsics::kinectV1(32, 24), 30.0, nullptr});
  for (int i = 0; i < frames; ++i) writer.write(numberedFrame(i));
  return folder;
}

TEST(Prefetcher, RecordedAsFastAsPossibleDropsNothingForASlowConsumer) {
  test::TempDir dir;
  RecordingSource source(makeRecording(dir, 12));
  PlaybackParams playback;
  playback.speed = 0;  // as fast as possible
  Prefetcher prefetcher(source, playback, 2);
  for (int i = 0; i < 12; ++i) {
    auto frame = prefetcher.next();
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->index, i);
    EXPECT_EQ(frame->depth(0, 0), 1000 + i);
    std::this_thread::sleep_for(2ms);  // slower than the reader
  }
  EXPECT_FALSE(prefetcher.next());
  EXPECT_EQ(prefetcher.dropped(), 0u);
}

TEST(Prefetcher, LiveSourceDropsTheOldestForASlowConsumerAndCountsIt) {
  FakeCamera camera(500us);
  Prefetcher prefetcher(camera, PlaybackParams{}, 2);
  std::int64_t last = -1;
  for (int i = 0; i < 10; ++i) {
    auto frame = prefetcher.next();
    ASSERT_TRUE(frame);
    EXPECT_GT(frame->index, last) << "frames stay in order";
    last = frame->index;
    std::this_thread::sleep_for(10ms);  // far slower than the camera
  }
  prefetcher.stop();
  EXPECT_GT(prefetcher.dropped(), 0u);
  // Every frame the camera made was either seen, dropped, or still queued at stop.
  EXPECT_GE(static_cast<std::int64_t>(prefetcher.dropped()) + 10, last + 1 - 2);
}

TEST(Prefetcher, RepeatWrapsToTheFirstFrame) {
  test::TempDir dir;
  RecordingSource source(makeRecording(dir, 3));
  PlaybackParams playback;
  playback.speed = 0;
  playback.repeat = true;
  Prefetcher prefetcher(source, playback);
  for (int expected : {0, 1, 2, 0, 1, 2, 0}) {
    auto frame = prefetcher.next();
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->index, expected);
  }
}

TEST(Prefetcher, PacesByTheRecordingsTimestamps) {
  test::TempDir dir;
  RecordingSource source(makeRecording(dir, 7));  // 6 frame gaps of 1/30 s = 0.2 s
  PlaybackParams playback;
  playback.speed = 2.0;
  const auto start = std::chrono::steady_clock::now();
  Prefetcher prefetcher(source, playback);
  while (prefetcher.next()) {
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // A lower bound only: pacing never plays faster than asked (a busy machine may be slower).
  EXPECT_GE(seconds, 0.2 / 2.0 * 0.9);
}

TEST(Prefetcher, PauseHoldsAndResumeContinues) {
  test::TempDir dir;
  RecordingSource source(makeRecording(dir, 4));
  PlaybackParams playback;
  playback.speed = 0;
  playback.pause = true;
  Prefetcher prefetcher(source, playback, 1);
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(source.position(), 0) << "a paused source reads nothing";
  playback.pause = false;
  prefetcher.setPlayback(playback);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(prefetcher.next()->index, i);
}

TEST(Prefetcher, ASourceErrorArrivesAfterTheFramesBeforeIt) {
  FakeCamera camera(100us, 3);
  Prefetcher prefetcher(camera, PlaybackParams{}, 8);
  std::vector<std::int64_t> seen;
  try {
    while (auto frame = prefetcher.next()) seen.push_back(frame->index);
    FAIL() << "the error was lost";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unplugged"), std::string::npos);
  }
  EXPECT_EQ(seen, (std::vector<std::int64_t>{0, 1, 2}));
}

TEST(BackgroundRecorder, WritesEveryFrameWhenTheDiskKeepsUp) {
  test::TempDir dir;
  BackgroundRecorder recorder(dir / "rec", {"test", CameraIntrinsics::kinectV1(32, 24), 30.0, nullptr}, 64);
  for (int i = 0; i < 40; ++i) recorder.record(numberedFrame(i));
  const auto stats = recorder.stop();
  EXPECT_EQ(stats.offered, 40);
  EXPECT_EQ(stats.written, 40);
  EXPECT_EQ(stats.dropped, 0);
  EXPECT_TRUE(stats.error.empty());
  RecordingSource source(dir / "rec");
  EXPECT_EQ(source.info().frame_count, 40);
}

TEST(BackgroundRecorder, NeverBlocksAndCountsWhatItDrops) {
  test::TempDir dir;
  const int width = 640, height = 480;
  BackgroundRecorder recorder(dir / "rec", {"test", CameraIntrinsics::kinectV1(width, height), 30.0, nullptr}, 1);
  cv::Mat1w noise(height, width);
  cv::randu(noise, 0, 65535);  // slow to compress: the writer falls behind
  for (int i = 0; i < 30; ++i) {
    Frame f;
    f.index = i;
    f.timestamp = i / 30.0;
    f.depth = noise;
    recorder.record(f);
  }
  const auto stats = recorder.stop();
  EXPECT_EQ(stats.offered, 30);
  EXPECT_GT(stats.dropped, 0);
  EXPECT_EQ(stats.written + stats.dropped, stats.offered);
  RecordingSource source(dir / "rec");
  EXPECT_EQ(source.info().frame_count, stats.written);
}

TEST(BackgroundRecorder, WaitingRecordKeepsEveryFrameOfASlowDisk) {
  test::TempDir dir;
  BackgroundRecorder recorder(dir / "rec", {"test", CameraIntrinsics::kinectV1(640, 480), 30.0, nullptr}, 1);
  cv::Mat1w noise(480, 640);
  cv::randu(noise, 0, 65535);
  for (int i = 0; i < 12; ++i) {
    Frame f;
    f.index = i;
    f.timestamp = i / 30.0;
    f.depth = noise;
    recorder.recordWaiting(f);
  }
  const auto stats = recorder.stop();
  EXPECT_EQ(stats.written, 12);
  EXPECT_EQ(stats.dropped, 0);
}

// A disk that fills up (simulated with a file-size limit) stops the recording
// with a message and keeps every frame written before it.
TEST(BackgroundRecorder, AFullDiskStopsTheRecordingAndKeepsWhatWasWritten) {
  test::TempDir dir;
  const auto folder = dir / "rec";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // writes past the limit fail with EFBIG instead
    BackgroundRecorder recorder(folder, {"test", CameraIntrinsics::kinectV1(320, 240), 30.0, nullptr}, 256);
    rlimit limit{60 * 1024, 60 * 1024};
    setrlimit(RLIMIT_FSIZE, &limit);
    cv::Mat1w noise(240, 320);
    cv::randu(noise, 0, 65535);  // ~150 KB a frame: the first frame already exceeds the limit
    Frame small = numberedFrame(0);
    small.depth = cv::Mat1w(240, 320, std::uint16_t{1000});  // compresses to almost nothing
    for (int i = 0; i < 3; ++i) {
      small.index = i;
      recorder.record(small);
    }
    Frame big = small;
    big.depth = noise;
    big.index = 3;
    recorder.record(big);
    recorder.record(small);
    const auto stats = recorder.stop();
    const bool ok = stats.written == 3 && stats.dropped == 2 && stats.error.find("cannot write") != std::string::npos;
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the recorder did not report the write error as expected";
  RecordingSource source(folder);
  EXPECT_EQ(source.info().frame_count, 3);
  Frame frame;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(source.read(frame));
}

}  // namespace
}  // namespace opensf
