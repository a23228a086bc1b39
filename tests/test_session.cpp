#include <algorithm>

#include <gtest/gtest.h>

#include "core/io/recording.h"
#include "core/session/script.h"
#include "core/session/tracking_session.h"
#include "core/util/error.h"
#include "tests/session_test_support.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

using namespace std::chrono_literals;
using test::pausedParams;
using test::run;

// A small recording whose frame i has a box at depth 1000 + 10*i mm.
std::filesystem::path writeRecording(const test::TempDir& dir, int frames) {
  const auto folder = dir / "rec";
  RecordingHeader header;
  header.source = "test";
  header.intrinsics = CameraIntrinsics::kinectV1(64, 48);
  RecordingWriter writer(folder, header);
  for (int i = 0; i < frames; ++i) {
    Frame frame;
    frame.index = i;
    frame.timestamp = i / 30.0;
    frame.depth = test::boxDepth(64, 48, 3000, {10, 10, 20, 20}, static_cast<std::uint16_t>(1000 + 10 * i));
    writer.write(frame);
  }
  return folder;
}


TEST(TrackingSession, ABadSourceNameIsAnErrorAndTheSessionStaysUsable) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  SessionStatus status = run(session, command::Open{"/no/such/recording"});
  EXPECT_NE(status.error.find("does not exist"), std::string::npos) << status.error;
  EXPECT_EQ(status.error_count, 1u);
  status = run(session, command::Open{writeRecording(dir, 5).string()});
  EXPECT_EQ(status.frame_index, 0);
  EXPECT_EQ(status.frame_count, 5);
  ASSERT_NE(session.latestResult(), nullptr);
  EXPECT_EQ(session.latestResult()->depth(20, 20), 1000);
}

TEST(TrackingSession, StepsSeeksAndStaysInRange) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeRecording(dir, 5).string()});
  EXPECT_EQ(run(session, command::Step{2}).frame_index, 2);
  EXPECT_EQ(run(session, command::Step{10}).frame_index, 4);
  EXPECT_EQ(run(session, command::Step{-1}).frame_index, 3);
  EXPECT_EQ(run(session, command::First{}).frame_index, 0);
  EXPECT_EQ(run(session, command::Last{}).frame_index, 4);
  EXPECT_EQ(run(session, command::Seek{1}).frame_index, 1);
  EXPECT_EQ(session.latestResult()->index, 1);
  EXPECT_EQ(session.latestResult()->depth(20, 20), 1010);
  const SessionStatus bad = run(session, command::Seek{7});
  EXPECT_NE(bad.error.find("frames 0 to 4"), std::string::npos) << bad.error;
  EXPECT_EQ(bad.frame_index, 1);
}

TEST(TrackingSession, AParameterChangedWhilePausedReprocessesTheFrame) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeRecording(dir, 3).string()});
  const SessionStatus before = run(session, command::Step{1});
  const SessionStatus after = run(session, command::SetParam{"segmentation.threshold", 0.2});
  EXPECT_EQ(after.frames_processed, before.frames_processed + 1);
  EXPECT_GT(after.params_version, before.params_version);
  EXPECT_EQ(after.frame_index, 1);
  EXPECT_DOUBLE_EQ(session.params().segmentation.threshold, 0.2);
  const SessionStatus bad = run(session, command::SetParam{"segmentation.threshold", 99.0});
  EXPECT_NE(bad.error.find("segmentation.threshold"), std::string::npos) << bad.error;
}

TEST(TrackingSession, PlaysToTheEndAsFastAsPossibleAndStops) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeRecording(dir, 6).string()});
  run(session, command::SetSpeed{0});
  run(session, command::Play{});
  for (int i = 0; i < 500 && session.status().playing; ++i) std::this_thread::sleep_for(5ms);
  const SessionStatus status = session.status();
  EXPECT_FALSE(status.playing);
  EXPECT_EQ(status.frame_index, 5);
  EXPECT_TRUE(session.params().playback.pause);
  EXPECT_EQ(session.timings().samples().size(), 6u);
}

TEST(TrackingSession, PacesPlaybackByTimestamps) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeRecording(dir, 4).string()});  // 3 gaps of 1/30 s
  const auto start = std::chrono::steady_clock::now();
  run(session, command::SetSpeed{0.5});
  run(session, command::Play{});
  for (int i = 0; i < 500 && session.status().playing; ++i) std::this_thread::sleep_for(2ms);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(session.status().frame_index, 3);
  EXPECT_GT(seconds, 0.17);  // 3 / 30 / 0.5 = 0.2 s
}

TEST(TrackingSession, RepeatStartsAgainAtTheFirstFrame) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeRecording(dir, 3).string()});
  run(session, command::SetSpeed{0});
  run(session, command::SetRepeat{true});
  run(session, command::Play{});
  for (int i = 0; i < 1000 && session.status().frames_processed < 8; ++i) std::this_thread::sleep_for(2ms);
  const SessionStatus status = run(session, command::Pause{});
  EXPECT_GE(status.frames_processed, 8u);  // 3 frames, wrapped at least twice
  EXPECT_FALSE(status.playing);
  EXPECT_TRUE(session.params().playback.repeat);
}

TEST(TrackingSession, SteppingBackGivesTheFirstPassResult) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeRecording(dir, 5).string()});
  run(session, command::Step{2});
  const auto first = session.latestResult();
  run(session, command::Step{2});
  run(session, command::Step{-2});
  const auto again = session.latestResult();
  ASSERT_NE(first, again);  // a new snapshot, not the old one
  EXPECT_EQ(again->index, 2);
  EXPECT_EQ(again->valid_pixels, first->valid_pixels);
  EXPECT_EQ(cv::countNonZero(again->depth != first->depth), 0);
}

// The capture thread reads ahead while playing; a seek stops it and playback
// goes on from the frame sought, in order, nothing from before the seek.
TEST(TrackingSession, ASeekWhilePlayingContinuesInOrderFromTheFrameSought) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeRecording(dir, 40).string()});
  run(session, command::SetSpeed{0.5});  // 15 frames a second: the seek lands mid-play
  run(session, command::Play{});
  for (int i = 0; i < 500 && session.status().frame_index < 2; ++i) std::this_thread::sleep_for(2ms);
  run(session, command::Seek{30});
  for (int i = 0; i < 1000 && session.status().frame_index < 33; ++i) std::this_thread::sleep_for(2ms);
  run(session, command::Pause{});
  // Shown: 0, 1, ..., k (before the seek), then 30, 31, ... (after it).
  std::vector<std::int64_t> shown;
  const TimingHistory timings = session.timings();
  for (const TimingSample& sample : timings.samples()) shown.push_back(sample.frame_index);
  const auto seek = std::find(shown.begin(), shown.end(), 30);
  ASSERT_NE(seek, shown.end());
  ASSERT_GE(seek - shown.begin(), 3);
  for (auto it = shown.begin(); it != shown.end(); ++it) {
    const std::int64_t expected = it < seek ? it - shown.begin() : 30 + (it - seek);
    EXPECT_EQ(*it, expected) << "frame " << (it - shown.begin()) << " shown";
  }
  const std::vector<std::int64_t> after_seek(seek, shown.end());
  ASSERT_GE(after_seek.size(), 4u);
  EXPECT_EQ(session.latestResult()->depth(20, 20), 1000 + 10 * after_seek.back());
}

// A live camera is read by the capture thread all the time it is open: while
// paused its frames are drained (never piling up in the driver) and a step
// shows the newest one, not one queued long ago.
TEST(TrackingSession, ALiveCameraIsDrainedWhilePausedAndAStepShowsItsNewestFrame) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  SessionStatus status = run(session, command::Open{"live:" + writeRecording(dir, 5).string()});
  EXPECT_FALSE(status.seekable);
  const std::int64_t first = status.frame_index;
  EXPECT_GE(first, 0);
  std::this_thread::sleep_for(400ms);  // about 12 frames at 30 fps
  status = run(session, command::Step{1});
  EXPECT_GE(status.frame_index, first + 3) << "a step shows the camera's newest frame";
  EXPECT_FALSE(status.playing);
  const SessionStatus bad = run(session, command::Step{-1});
  EXPECT_NE(bad.error.find("live source"), std::string::npos) << bad.error;
}

TEST(Script, ABadLineNamesItsNumber) {
  try {
    parseScript("open x\n# fine\nstep 2\nfly away\n", "t.script");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.script:4: unknown command 'fly'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseScript("set nope.x=1", "t"), Error);
  EXPECT_THROW(parseScript("set segmentation.threshold=99", "t"), Error);
  EXPECT_THROW(parseScript("step many", "t"), Error);
  EXPECT_THROW(parseScript("layout sideways", "t"), Error);
  EXPECT_EQ(parseScript("layout reset", "t").at(0).kind, ScriptStep::Kind::ResetLayout);
  EXPECT_THROW(parseScript("view3d colour rainbow", "t"), Error);
  EXPECT_THROW(parseScript("view3d limits", "t"), Error);
  const ScriptStep user = parseScript("view3d colour user", "t").at(0);
  EXPECT_EQ(user.kind, ScriptStep::Kind::ViewOption);
  EXPECT_EQ(user.text, "colour");
  EXPECT_EQ(user.number, 1);
  EXPECT_EQ(parseScript("view3d limits off", "t").at(0).number, 0);
}

class NoHost : public ScriptHost {
 public:
  void requestScreenshot(const std::filesystem::path&) override {}
};

void runScript(ScriptRunner& runner, TrackingSession& session) {
  NoHost host;
  for (int i = 0; i < 2000 && !runner.finished(); ++i) {
    runner.update(session, host);
    std::this_thread::sleep_for(1ms);
  }
}

TEST(Script, DrivesTheSessionAndChecksExpectations) {
  test::TempDir dir("session");
  TrackingSession session(pausedParams());
  const std::string text = "open " + writeRecording(dir, 5).string() +
                           "\nstep 3\nexpect frame 3\nset segmentation.threshold=0.2\n"
                           "expect param segmentation.threshold 0.2\nopen /nope\nexpect error does not exist\n"
                           "expect frame 3\nquit\n";
  ScriptRunner runner(parseScript(text, "ok.script"), "ok.script");
  runScript(runner, session);
  EXPECT_FALSE(runner.failed()) << runner.failure();
  EXPECT_TRUE(runner.quitRequested());

  ScriptRunner failing(parseScript("step 1\nexpect frame 0\n", "bad.script"), "bad.script");
  runScript(failing, session);
  EXPECT_EQ(failing.failure(), "bad.script:2: expected frame 0, frame 4 is on show");
}

}  // namespace
}  // namespace opensf
