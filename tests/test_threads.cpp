// The hand-overs between threads, stressed so ThreadSanitizer (./dev tsan)
// sees every path: the frame queue between the capture thread and the
// tracker, the tracking session's command queue and snapshots.
#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/io/recording.h"
#include "core/session/tracking_session.h"
#include "core/sources/frame_queue.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

using namespace std::chrono_literals;

Frame tinyFrame(std::int64_t index) {
  Frame f;
  f.index = index;
  f.depth = cv::Mat1w(2, 2, static_cast<std::uint16_t>(index & 0xffff));
  return f;
}

TEST(FrameQueue, BlockingQueueHandsEveryFrameAcrossInOrder) {
  FrameQueue queue(3, FrameQueue::WhenFull::Block);
  constexpr int kFrames = 3000;
  std::thread producer([&] {
    for (int i = 0; i < kFrames; ++i) ASSERT_TRUE(queue.push(tinyFrame(i)));
    queue.close();
  });
  std::int64_t expected = 0;
  while (auto frame = queue.pop()) {
    ASSERT_EQ(frame->index, expected);
    ASSERT_EQ(frame->depth(1, 1), static_cast<std::uint16_t>(expected & 0xffff));
    ++expected;
  }
  producer.join();
  EXPECT_EQ(expected, kFrames);
  EXPECT_EQ(queue.dropped(), 0u);
}

TEST(FrameQueue, DropOldestCountsEveryFrameItThrowsAway) {
  FrameQueue queue(2, FrameQueue::WhenFull::DropOldest);
  constexpr int kFrames = 3000;
  std::thread producer([&] {
    for (int i = 0; i < kFrames; ++i) ASSERT_TRUE(queue.push(tinyFrame(i)));
    queue.close();
  });
  std::int64_t received = 0, last = -1;
  while (auto frame = queue.pop()) {
    EXPECT_GT(frame->index, last) << "frames stay in order";
    last = frame->index;
    ++received;
    if (received % 64 == 0) std::this_thread::yield();
  }
  producer.join();
  EXPECT_EQ(received + static_cast<std::int64_t>(queue.dropped()), kFrames);
  EXPECT_EQ(last, kFrames - 1) << "the newest frame is never the one dropped";
}

TEST(FrameQueue, CloseWakesABlockedProducerAndABlockedConsumer) {
  FrameQueue full(1, FrameQueue::WhenFull::Block);
  ASSERT_TRUE(full.push(tinyFrame(0)));
  std::atomic<bool> push_returned{false};
  std::thread producer([&] {
    EXPECT_FALSE(full.push(tinyFrame(1))) << "a closed queue takes nothing";
    push_returned = true;
  });
  FrameQueue empty(1, FrameQueue::WhenFull::Block);
  std::thread consumer([&] { EXPECT_FALSE(empty.pop()); });
  std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(push_returned) << "push waits for room";
  full.close();
  empty.close();
  producer.join();
  consumer.join();
  EXPECT_TRUE(push_returned);
  EXPECT_TRUE(full.pop()) << "what was queued before close is still drained";
  EXPECT_FALSE(full.pop());
}

std::filesystem::path writeRecording(const test::TempDir& dir, int frames) {
  const auto folder = dir / "rec";
  RecordingWriter writer(folder, {"test", CameraIntrinsics::kinectV1(64, 48), 30.0, nullptr});
  for (int i = 0; i < frames; ++i) {
    Frame frame;
    frame.index = i;
    frame.timestamp = i / 30.0;
    frame.depth = test::boxDepth(64, 48, 3000, {10, 10, 20, 20}, static_cast<std::uint16_t>(1000 + 10 * i));
    writer.write(frame);
  }
  return folder;
}

// Two UI-like threads post commands while a third reads every snapshot, as
// the workbench's panels do; the session handles all of them and stays in range.
TEST(TrackingSession, CommandsFromTwoThreadsWhileSnapshotsAreRead) {
  test::TempDir dir("threads");
  ParamSet params;
  params.playback.pause = true;
  TrackingSession session(params);
  ASSERT_TRUE(session.waitFor(session.post(command::Open{writeRecording(dir, 6).string()}), 10s));
  std::atomic<bool> done{false};
  std::thread reader([&] {
    while (!done) {
      const auto result = session.latestResult();
      const SessionStatus status = session.status();
      if (result) {
        EXPECT_LT(result->index, 6);
      }
      EXPECT_LT(status.frame_index, 6);
      (void)session.params();
      (void)session.timings();
    }
  });
  auto poster = [&](int seed) {
    for (int i = 0; i < 150; ++i) {
      switch ((i + seed) % 5) {
        case 0: session.post(command::Step{1}); break;
        case 1: session.post(command::Step{-1}); break;
        case 2: session.post(command::Seek{(i * 7 + seed) % 6}); break;
        case 3: session.post(command::SetParam{"segmentation.threshold", 0.1 + 0.001 * (i % 50)}); break;
        default: session.post(command::TogglePlay{}); break;
      }
    }
  };
  std::thread a(poster, 0), b(poster, 3);
  a.join();
  b.join();
  const auto last = session.post(command::Pause{});
  EXPECT_TRUE(session.waitFor(last, 30s));
  done = true;
  reader.join();
  const SessionStatus status = session.status();
  EXPECT_EQ(status.commands_done, last);
  EXPECT_GE(status.frame_index, 0);
  EXPECT_LT(status.frame_index, 6);
}

// The session opens sources with its own parameters (synthetic.*, device
// settings), as openSource() does in the CLI.
TEST(TrackingSession, OpensSourcesWithTheSessionsParameters) {
  ParamSet params;
  params.playback.pause = true;
  params.synthetic.resolution = "320x240";
  TrackingSession session(params);
  ASSERT_TRUE(session.waitFor(session.post(command::Open{"synthetic"}), 10s));
  const auto result = session.latestResult();
  ASSERT_NE(result, nullptr) << session.status().error;
  EXPECT_EQ(result->depth.cols, 320);
  EXPECT_EQ(result->depth.rows, 240);
}

}  // namespace
}  // namespace opensf
