#pragma once
// TrackingSession: owns the open Source and the Pipeline and runs them on
// its own tracking thread. Callers (the workbench UI, scripts, tests) post
// SessionCommands and read immutable snapshots: the latest FrameResult, a
// SessionStatus, the parameters and the timing history. Nothing here ever
// makes a caller wait for a frame to be read or processed.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/io/background_recorder.h"
#include "core/pipeline/frame_result.h"
#include "core/pipeline/param_set.h"
#include "core/pipeline/pipeline.h"
#include "core/session/session_command.h"
#include "core/session/state_cache.h"
#include "core/session/timing_history.h"
#include "core/sources/prefetcher.h"
#include "core/sources/source.h"

namespace opensf {

struct SessionStatus {
  std::string source_name;  // empty while nothing is open
  std::string source_description;
  std::string source_kind;  // SourceInfo::kind: "recording", "synthetic", "openni", ...
  // The recorder may write .oni (OpenNI2's own recorder): an OpenNI2 device only.
  bool can_record_oni = false;
  std::vector<std::string> source_notes;
  bool seekable = false;
  std::int64_t frame_count = -1;  // -1: live or unbounded
  std::int64_t frame_index = -1;  // the frame latestResult() holds; -1: none yet
  double timestamp = 0;
  bool playing = false;
  double speed = 1.0;  // <= 0: as fast as possible
  bool repeat = false;
  double tracking_fps = 0;            // frames shown per second over the last second
  std::uint64_t frames_processed = 0;  // frames shown since the session started
  std::uint64_t commands_done = 0;     // serial of the last command handled
  std::uint64_t params_version = 0;    // bumped whenever a parameter changes
  std::string error;                   // the latest error, for the window
  std::uint64_t error_count = 0;       // bumped with every error
  std::string message;                 // the latest note ("saved preset ...")
  // Temporal state kept for stepping back (see PipelineStateCache).
  std::size_t states_cached = 0;
  std::size_t state_bytes = 0;
  std::uint64_t frames_replayed = 0;  // processed only to rebuild a state no cache entry held
  // The recorder (the counts are read when status() is called).
  bool recording = false;
  std::string recording_folder;       // the current or the last recording (a folder or FILE.oni)
  bool recording_oni = false;         // recording_folder is an OpenNI2 .oni file
  double recording_seconds = 0;       // since it started
  // Frames written; for .oni the frames shown while OpenNI2 recorded (it
  // writes every frame the device streams, and does not say how many).
  std::int64_t recording_written = 0;
  std::int64_t recording_dropped = 0;  // the writer was behind: never waited for
};

class TrackingSession {
 public:
  explicit TrackingSession(const ParamSet& params = {}, StateCachePolicy state_cache = {});
  ~TrackingSession();
  TrackingSession(const TrackingSession&) = delete;
  TrackingSession& operator=(const TrackingSession&) = delete;

  // Queues a command; returns its serial (see SessionStatus::commands_done).
  std::uint64_t post(SessionCommand command);

  std::shared_ptr<const FrameResult> latestResult() const;
  SessionStatus status() const;
  ParamSet params() const;
  TimingHistory timings() const;

  // For scripts and tests only (the UI polls status() instead): blocks until
  // the command with `serial` has been handled, or the timeout passes.
  bool waitFor(std::uint64_t serial, std::chrono::milliseconds timeout) const;

 private:
  using Clock = std::chrono::steady_clock;

  void run();
  void handle(const SessionCommand& command);
  void handleBatch(std::deque<SessionCommand>& batch);
  void openNamed(const std::string& name);
  void setParam(const std::string& key, const ParamValue& value);
  void paramsChanged(bool affects_result, const ParamSet& before);
  void setPlaying(bool playing);
  void stepBy(std::int64_t count);
  void requestFrame(std::int64_t index);
  void showRequestedFrame();
  void showFrame(std::int64_t index);
  void prepareStateFor(std::int64_t index);
  void keepState(std::int64_t index);
  Prefetcher& readAhead();
  void stopReadAhead();
  PlaybackParams readAheadPlayback() const;
  void wakeUp();
  void showLiveFrame();
  bool commandWaiting() const;
  void advancePlayback();
  void processAndPublish(const Frame& frame);
  void startRecording(const std::filesystem::path& target);
  void startOniRecording(const std::filesystem::path& file);
  void stopRecording();
  void recordShown(const Frame& frame);
  void reportError(const std::string& message);
  void note(const std::string& message);
  std::int64_t lastIndex() const;
  RecordedSource* recorded() const;

  // Tracking-thread state: touched only by run() and what it calls.
  ParamSet params_;
  std::unique_ptr<Source> source_;
  std::unique_ptr<Pipeline> pipeline_;
  std::int64_t current_ = -1;          // index of the frame on show
  double current_timestamp_ = 0;
  std::int64_t next_sequential_ = 0;   // the frame the pipeline state is ready for
  std::optional<std::int64_t> requested_;  // frame to show once the batch is handled
  bool reprocess_ = false;             // a parameter changed: show the current frame again
  bool playing_ = false;
  PipelineStateCache states_;         // recorded sources: the state before each frame, bounded
  std::uint64_t frames_replayed_ = 0;
  // The capture thread (the same Prefetcher the CLI reads through): for a
  // recording while it plays (frames from the one after the frame on show,
  // paced by their timestamps), for a live source all the time it is open
  // (the camera is drained even while paused). Stopped before the tracking
  // thread reads or seeks the source itself (steps, seeks, replays).
  std::unique_ptr<Prefetcher> read_ahead_;
  std::deque<Clock::time_point> shown_times_;  // for tracking_fps
  std::int64_t last_recorded_ = -1;    // a frame shown again (re-processed) is not recorded twice
  bool oni_recording_ = false;         // source_ (an OpenNI2 device) is recording to .oni
  std::int64_t oni_frames_ = 0;

  // Shared with callers, under their mutexes.
  mutable std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<SessionCommand> queue_;
  std::uint64_t posted_ = 0;
  bool stopping_ = false;

  mutable std::mutex publish_mutex_;
  mutable std::condition_variable done_cv_;
  std::shared_ptr<const FrameResult> latest_;
  SessionStatus status_;
  ParamSet published_params_;
  TimingHistory timings_;
  // Written by the tracking thread under publish_mutex_; its stats() are
  // read by status(). Stopping (flushing the queue) happens on closer_, so
  // neither tracking nor the UI waits for the disk.
  std::shared_ptr<BackgroundRecorder> recorder_;
  Clock::time_point recording_started_{};
  std::thread closer_;

  std::thread thread_;  // last: starts after everything above exists
};

}  // namespace opensf
