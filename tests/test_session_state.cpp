// Stepping back and live tuning through the kept pipeline states: a frame
// shown again (step back, seek, a parameter changed while paused) comes from
// the state it had before it on the first pass, bit for bit, without
// replaying the recording from frame 0.
#include <cstring>

#include <gtest/gtest.h>

#include "core/io/recording.h"
#include "core/params/preset.h"
#include "core/pipeline/pipeline.h"
#include "core/session/state_cache.h"
#include "core/session/tracking_session.h"
#include "core/sources/recording_source.h"
#include "core/sources/source_factory.h"
#include "core/synthetic/synthetic_source.h"
#include "tests/session_test_support.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

using test::pausedParams;
using test::run;

// The empty room (frame 0, the background) and then `frames` frames of a
// clip with the person in view, as a 320x240 recording (fast under ASan).
std::filesystem::path writeSyntheticRecording(const test::TempDir& dir, int frames) {
  SyntheticParams params;
  params.resolution = "320x240";
  auto clip = openSyntheticSource("synthetic:wave_right", params);
  const auto folder = dir / "rec";
  RecordingHeader header;
  header.source = "synthetic:wave_right";
  header.intrinsics = clip->info().intrinsics;
  RecordingWriter writer(folder, header);
  const std::int64_t first_posed = clip->frameCount() / 2;
  for (int i = 0; i <= frames; ++i) {
    clip->seek(i == 0 ? 0 : first_posed + i);
    Frame frame;
    EXPECT_TRUE(clip->read(frame));
    frame.index = i;
    frame.timestamp = i / 30.0;
    writer.write(frame);
  }
  return folder;
}


bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  if (a.size != b.size || a.type() != b.type()) return false;
  const cv::Mat ca = a.isContinuous() ? a : a.clone();
  const cv::Mat cb = b.isContinuous() ? b : b.clone();
  return std::memcmp(ca.data, cb.data, ca.total() * ca.elemSize()) == 0;
}

bool sameVector(const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return std::memcmp(a.data(), b.data(), sizeof(float) * 3) == 0; }

// Everything temporal state can change, compared bit for bit.
void expectSameResult(const FrameResult& a, const FrameResult& b) {
  SCOPED_TRACE("frame " + std::to_string(a.index));
  EXPECT_EQ(a.index, b.index);
  EXPECT_TRUE(sameBytes(a.background, b.background));
  EXPECT_TRUE(sameBytes(a.segment.user_map, b.segment.user_map));
  EXPECT_TRUE(sameBytes(a.segment.user_mask, b.segment.user_mask));
  EXPECT_EQ(a.segment.user_id, b.segment.user_id);
  EXPECT_TRUE(sameBytes(a.geodesic.distance_padded, b.geodesic.distance_padded));
  ASSERT_EQ(a.features.points.size(), b.features.points.size());
  for (std::size_t i = 0; i < a.features.points.size(); ++i) {
    EXPECT_TRUE(sameVector(a.features.points[i].position, b.features.points[i].position));
    EXPECT_EQ(a.features.points[i].geodesic, b.features.points[i].geodesic);
  }
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    const Track& ta = a.tracks[i];
    const Track& tb = b.tracks[i];
    EXPECT_EQ(ta.id, tb.id);
    EXPECT_EQ(ta.state, tb.state);
    EXPECT_EQ(ta.age, tb.age);
    EXPECT_TRUE(sameVector(ta.position, tb.position));
    EXPECT_TRUE(sameVector(ta.velocity, tb.velocity));
    EXPECT_EQ(ta.kf_state, tb.kf_state);
    EXPECT_EQ(ta.kf_cov, tb.kf_cov);
    EXPECT_EQ(ta.summed_speed, tb.summed_speed);
  }
  EXPECT_EQ(a.skeleton.fitted, b.skeleton.fitted);
  ASSERT_EQ(a.skeleton.joints.size(), b.skeleton.joints.size());
  for (std::size_t i = 0; i < a.skeleton.joints.size(); ++i)
    EXPECT_TRUE(sameVector(a.skeleton.joints[i].position, b.skeleton.joints[i].position));
}

// Steps 1..k one at a time, returning each frame's first-pass result.
std::vector<std::shared_ptr<const FrameResult>> firstPass(TrackingSession& session, int k) {
  std::vector<std::shared_ptr<const FrameResult>> results{session.latestResult()};
  for (int i = 1; i <= k; ++i) {
    EXPECT_EQ(run(session, command::Step{1}).frame_index, i);
    results.push_back(session.latestResult());
  }
  return results;
}

TEST(SessionState, SteppingBackAndForwardAgainGivesTheFirstPassBitForBit) {
  test::TempDir dir("session_state");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeSyntheticRecording(dir, 12).string()});
  const auto first = firstPass(session, 12);
  int with_tracks = 0;
  for (const auto& r : first) with_tracks += r->tracks.empty() ? 0 : 1;
  ASSERT_GE(with_tracks, 8) << "the clip should show a tracked person for the test to mean anything";
  const std::uint64_t replayed = session.status().frames_replayed;

  EXPECT_EQ(run(session, command::Step{-7}).frame_index, 5);
  expectSameResult(*session.latestResult(), *first[5]);
  for (int i = 6; i <= 12; ++i) {
    run(session, command::Step{1});
    expectSameResult(*session.latestResult(), *first[static_cast<std::size_t>(i)]);
  }
  run(session, command::Seek{2});
  expectSameResult(*session.latestResult(), *first[2]);
  run(session, command::Last{});
  expectSameResult(*session.latestResult(), *first[12]);
  // All of it came from kept states: nothing was replayed to get there.
  EXPECT_EQ(session.status().frames_replayed, replayed);
  EXPECT_EQ(session.status().states_cached, 13u);
}

TEST(SessionState, BeyondTheKeptStatesItReplaysOnlyFromTheNearestKeyframe) {
  test::TempDir dir("session_state");
  StateCachePolicy policy;
  policy.dense_frames = 2;
  policy.keyframe_interval = 5;
  TrackingSession session(pausedParams(), policy);
  run(session, command::Open{writeSyntheticRecording(dir, 20).string()});
  const auto first = firstPass(session, 20);
  // Frames 18..20 near the one on show, keyframes 0, 5, 10, 15.
  EXPECT_EQ(session.status().states_cached, 7u);
  const std::uint64_t replayed = session.status().frames_replayed;

  run(session, command::Seek{13});  // from the keyframe before 10: frames 10, 11, 12 replayed
  EXPECT_EQ(session.status().frames_replayed, replayed + 3);
  expectSameResult(*session.latestResult(), *first[13]);
  run(session, command::Step{-1});  // 12 was kept on the way
  EXPECT_EQ(session.status().frames_replayed, replayed + 3);
  expectSameResult(*session.latestResult(), *first[12]);
  run(session, command::Seek{3});
  expectSameResult(*session.latestResult(), *first[3]);
  run(session, command::Seek{19});
  expectSameResult(*session.latestResult(), *first[19]);
}

TEST(SessionState, AParameterChangedWhilePausedReprocessesFromTheStateBeforeTheFrame) {
  test::TempDir dir("session_state");
  const auto folder = writeSyntheticRecording(dir, 8);
  TrackingSession session(pausedParams());
  run(session, command::Open{folder.string()});
  const auto first = firstPass(session, 8);
  ASSERT_GT(first[8]->segment.user_pixels, 0);

  const std::uint64_t replayed = session.status().frames_replayed;
  run(session, command::SetParam{"segmentation.eroding_size", 9});
  const auto changed = session.latestResult();
  EXPECT_EQ(changed->index, 8);
  EXPECT_NE(changed->segment.user_pixels, first[8]->segment.user_pixels);  // at once, while paused
  EXPECT_EQ(session.status().frames_replayed, replayed);

  // What a pipeline gives that ran frames 0..7 with the old value and frame 8 with the new one.
  RecordingSource recording(folder);
  Pipeline pipeline(ParamSet{}, recording.info().intrinsics);
  FrameResult expected;
  Frame frame;
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(recording.read(frame));
    pipeline.process(frame, expected);
  }
  ParamSet tuned;
  tuned.segmentation.eroding_size = 9;
  pipeline.setParams(tuned);
  ASSERT_TRUE(recording.read(frame));
  pipeline.process(frame, expected);
  expectSameResult(*changed, expected);

  // Back to the old value: the first pass's result again.
  run(session, command::SetParam{"segmentation.eroding_size", 3});
  expectSameResult(*session.latestResult(), *first[8]);
}

TEST(SessionState, AnotherBackgroundModelRebuildsTheStateFromFrameZero) {
  test::TempDir dir("session_state");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeSyntheticRecording(dir, 6).string()});
  firstPass(session, 6);
  const std::uint64_t replayed = session.status().frames_replayed;
  run(session, command::SetParam{"background.method", std::string("median")});
  EXPECT_EQ(session.status().frames_replayed, replayed + 6);  // frames 0..5 relearnt with the median
  EXPECT_EQ(session.status().frame_index, 6);
}

TEST(SessionRecorder, RecordsEachNewFrameShownWithThePresetAndTheRecordingOpens) {
  test::TempDir dir("session_state");
  TrackingSession session(pausedParams());
  run(session, command::Open{writeSyntheticRecording(dir, 6).string()});
  run(session, command::SetParam{"segmentation.threshold", 0.2});
  const auto out = dir / "out";
  SessionStatus status = run(session, command::StartRecording{out});
  EXPECT_TRUE(status.recording) << status.error;
  EXPECT_EQ(status.recording_folder, out.string());
  run(session, command::Step{3});                                // frame 3, shown
  run(session, command::SetParam{"segmentation.eroding_size", 5});  // frame 3 again: not recorded twice
  run(session, command::Step{1});                                // frame 4
  const SessionStatus again = run(session, command::StartRecording{dir / "other"});
  EXPECT_NE(again.error.find("already recording"), std::string::npos) << again.error;
  run(session, command::StopRecording{});

  status = run(session, command::Open{out.string()});  // waits for the writer to close
  EXPECT_TRUE(status.error.empty()) << status.error;
  EXPECT_EQ(status.frame_count, 2);
  EXPECT_EQ(status.recording_written, 2);
  EXPECT_EQ(status.recording_dropped, 0);
  RecordingSource recording(out);
  EXPECT_TRUE(recording.recording().complete);
  EXPECT_TRUE(recording.recording().hasTruth());
  ASSERT_TRUE(recording.recording().header.preset.is_object());
  ParamSet loaded;
  applyPreset(recording.recording().header.preset, loaded, "recording.json");
  EXPECT_DOUBLE_EQ(loaded.segmentation.threshold, 0.2);  // the values in use when it started
}

TEST(SessionRecorder, ABadFolderIsOneErrorAndNothingRecords) {
  test::TempDir dir("session_state");
  TrackingSession session(pausedParams());
  SessionStatus status = run(session, command::StartRecording{dir / "out"});
  EXPECT_NE(status.error.find("no source is open"), std::string::npos) << status.error;
  run(session, command::Open{writeSyntheticRecording(dir, 2).string()});
  status = run(session, command::StartRecording{dir / "rec"});  // the source's own, non-empty folder
  EXPECT_NE(status.error.find("not empty"), std::string::npos) << status.error;
  EXPECT_FALSE(status.recording);
}

cv::Mat1w filled(std::uint16_t value) { return cv::Mat1w(100, 100, value); }

TEST(PipelineStateCache, KeepsTheBudgetAndSharesEqualImages) {
  StateCachePolicy policy;
  policy.dense_frames = 1000;
  policy.max_bytes = 10 * 100 * 100 * 2;  // ten distinct backgrounds
  PipelineStateCache cache(policy);
  for (int i = 0; i < 30; ++i) {
    PipelineState state;
    state.segmenter.background.background = filled(1000);  // the same pixels every time
    cache.store(i, std::move(state), i);
  }
  EXPECT_EQ(cache.size(), 30u);
  EXPECT_EQ(cache.bytes(), 100u * 100u * 2u);  // one copy

  for (int i = 30; i < 60; ++i) {
    PipelineState state;
    state.segmenter.background.background = filled(static_cast<std::uint16_t>(i));
    cache.store(i, std::move(state), i);
  }
  EXPECT_LE(cache.bytes(), policy.max_bytes);
  std::int64_t found = -1;
  ASSERT_NE(cache.latestAtOrBefore(59, found), nullptr);
  EXPECT_EQ(found, 59);  // the ones nearest the frame on show stay
  EXPECT_EQ(cache.latestAtOrBefore(5, found), nullptr);  // the furthest went first

  cache.dropAfter(55);
  ASSERT_NE(cache.latestAtOrBefore(59, found), nullptr);
  EXPECT_EQ(found, 55);
}

}  // namespace
}  // namespace opensf
