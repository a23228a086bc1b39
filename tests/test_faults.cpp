// Faults a recording must survive (issue 8): a camera unplugged mid-stream
// and a full disk. kill -9 is covered by Recording.KilledMidRecordingStaysReadable
// (the writer) and tests/cli_faults_test.sh (the whole `opensf record`).
#include <cerrno>
#include <chrono>
#include <cstring>
#include <functional>
#include <thread>

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <opencv2/core.hpp>

#include "core/io/background_recorder.h"
#include "core/io/recording.h"
#include "core/session/tracking_session.h"
#include "core/sources/prefetcher.h"
#include "core/sources/recording_source.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

using namespace std::chrono_literals;

ParamSet smallSynthetic() {
  ParamSet params;
  params.synthetic.resolution = "320x240";
  return params;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Faults, UnplugSourceNamesAreChecked) {
  EXPECT_NE(errorOf([] { openSource("unplug:x:synthetic"); }).find("unplug:N:SOURCE"), std::string::npos);
  EXPECT_NE(errorOf([] { openSource("unplug:3"); }).find("unplug:N:SOURCE"), std::string::npos);
  EXPECT_NE(errorOf([] { openSource("unplug:3:/no/such/folder"); }).find("does not exist"), std::string::npos);
  const auto source = openSource("unplug:3:synthetic", smallSynthetic());
  EXPECT_FALSE(source->seekable()) << "it plays as a live camera";
  EXPECT_EQ(source->info().frame_count, -1);
  EXPECT_EQ(source->info().intrinsics.width, 320);
}

// What `opensf record` does with a live camera: the frames before the unplug
// are all in the recording, bit for bit, and the error says what happened.
TEST(Faults, RecordingAnUnpluggedCameraKeepsEveryFrameBeforeIt) {
  test::TempDir dir("faults");
  const auto folder = dir / "rec";
  const auto camera = openSource("unplug:4:synthetic", smallSynthetic());
  const SourceInfo& info = camera->info();
  std::vector<cv::Mat1w> produced;
  std::string stopped_by;
  BackgroundRecorder::Stats stats;
  {
    BackgroundRecorder recorder(folder, {info.name, info.intrinsics, info.fps, nullptr});
    Prefetcher prefetcher(*camera, PlaybackParams{});
    try {
      while (auto frame = prefetcher.next()) {
        produced.push_back(frame->depth.clone());
        recorder.record(*frame);
      }
    } catch (const Error& e) {
      stopped_by = e.what();
    }
    stats = recorder.stop();
  }
  EXPECT_NE(stopped_by.find("unplugged after 4 frames"), std::string::npos) << stopped_by;
  ASSERT_EQ(produced.size(), 4u);
  EXPECT_EQ(stats.written, 4);
  EXPECT_EQ(stats.dropped, 0);
  EXPECT_TRUE(stats.error.empty()) << stats.error;

  RecordingSource recording(folder);
  ASSERT_EQ(recording.info().frame_count, 4);
  Frame frame;
  for (std::size_t i = 0; i < produced.size(); ++i) {
    ASSERT_TRUE(recording.read(frame));
    EXPECT_EQ(cv::norm(frame.depth, produced[i], cv::NORM_INF), 0.0) << "frame " << i;
  }
}

// The workbench's tracking thread: playback stops, the status says why, and
// the session opens the next source as usual.
TEST(Faults, TheTrackingSessionSaysTheCameraWasUnpluggedAndStaysUsable) {
  TrackingSession session(smallSynthetic());
  ASSERT_TRUE(session.waitFor(session.post(command::Open{"unplug:3:synthetic"}), 10s));
  session.post(command::Play{});
  for (int i = 0; i < 1000 && session.status().error.empty(); ++i) std::this_thread::sleep_for(10ms);
  SessionStatus status = session.status();
  EXPECT_NE(status.error.find("unplugged after 3 frames"), std::string::npos) << status.error;
  EXPECT_FALSE(status.playing);
  EXPECT_EQ(status.frames_processed, 3u);
  EXPECT_EQ(status.frame_index, 2) << "the last frame before the unplug stays on show";
  ASSERT_NE(session.latestResult(), nullptr);

  ASSERT_TRUE(session.waitFor(session.post(command::Open{"synthetic"}), 10s));
  status = session.status();
  EXPECT_EQ(status.source_name, "synthetic");
  EXPECT_EQ(status.frame_index, 0);
}

// A small tmpfs, mounted for the test when we may (root); the reason otherwise.
class SmallTmpfs {
 public:
  explicit SmallTmpfs(const std::filesystem::path& where, const char* size) : path_(where) {
    std::filesystem::create_directories(path_);
    if (::geteuid() != 0) {
      why_not_ = "mounting a tmpfs needs root";
    } else if (::mount("tmpfs", path_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, (std::string("size=") + size).c_str()) != 0) {
      why_not_ = std::string("mount -t tmpfs failed: ") + std::strerror(errno);
    } else {
      mounted_ = true;
    }
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& whyNot() const { return why_not_; }

 private:
  std::filesystem::path path_;
  bool mounted_ = false;
  std::string why_not_;
};

// A real full disk (ENOSPC, not the file-size limit of
// BackgroundRecorder.AFullDiskStopsTheRecordingAndKeepsWhatWasWritten): the
// recording stops with a message naming the file and the cause, every frame
// written before it reads back bit for bit, no temporary file is left.
TEST(Faults, AFullDiskStopsTheRecordingWithAClearMessageAndKeepsWhatWasWritten) {
  test::TempDir dir("faults");
  SmallTmpfs disk(dir / "disk", "2m");
  if (!disk.mounted()) GTEST_SKIP() << "needs a 2 MB tmpfs to fill: " << disk.whyNot();
  const auto folder = dir / "disk" / "rec";
  const int offered = 40;  // ~150 KB each: the disk is full after about 13
  std::vector<cv::Mat1w> produced;
  BackgroundRecorder::Stats stats;
  {
    BackgroundRecorder recorder(folder, {"test", CameraIntrinsics::kinectV1(320, 240), 30.0, nullptr});
    cv::RNG rng(8);
    for (int i = 0; i < offered; ++i) {
      Frame frame;
      frame.index = i;
      frame.timestamp = i / 30.0;
      frame.depth = cv::Mat1w(240, 320);
      rng.fill(frame.depth, cv::RNG::UNIFORM, 0, 65535);  // incompressible
      produced.push_back(frame.depth.clone());
      recorder.recordWaiting(frame);
    }
    stats = recorder.stop();
  }
  EXPECT_NE(stats.error.find("No space left on device"), std::string::npos) << stats.error;
  EXPECT_NE(stats.error.find(folder.string()), std::string::npos) << "the message names the file: " << stats.error;
  EXPECT_GT(stats.written, 0);
  EXPECT_LT(stats.written, offered);
  EXPECT_EQ(stats.written + stats.dropped, offered) << "every frame is written or counted as dropped";
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    EXPECT_NE(entry.path().extension(), ".tmp") << "left behind: " << entry.path();

  RecordingSource recording(folder);
  ASSERT_GE(recording.info().frame_count, stats.written);
  bool said_not_closed = false;
  for (const auto& note : recording.info().notes) said_not_closed |= note.find("not closed") != std::string::npos;
  EXPECT_TRUE(said_not_closed);
  Frame frame;
  for (std::int64_t i = 0; i < recording.info().frame_count; ++i) {
    ASSERT_TRUE(recording.read(frame));
    EXPECT_EQ(cv::norm(frame.depth, produced[static_cast<std::size_t>(i)], cv::NORM_INF), 0.0) << "frame " << i;
  }
}

}  // namespace
}  // namespace opensf
