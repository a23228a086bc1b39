#include "core/session/tracking_session.h"

#include <algorithm>
#include <exception>
#include <utility>

#include "core/params/preset.h"
#include "core/sources/openni_source.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"

namespace opensf {
namespace {

// How long a step or an open waits for a live camera's next frame before
// saying it has none (the tracking thread only: the UI never waits).
constexpr auto kLiveFrameWait = std::chrono::seconds(5);
// Live frames queued: few, so what is shown is close to what the camera sees.
constexpr std::size_t kLiveQueue = 2;
constexpr std::size_t kRecordedQueue = 4;

bool isPlaybackKey(const std::string& key) { return key.rfind("playback.", 0) == 0; }

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

TrackingSession::TrackingSession(const ParamSet& params, StateCachePolicy state_cache)
    : params_(params), states_(state_cache), published_params_(params), thread_([this] { run(); }) {
  std::lock_guard lock(publish_mutex_);  // the thread runs already
  status_.speed = params.playback.speed;
  status_.repeat = params.playback.repeat;
}

TrackingSession::~TrackingSession() {
  {
    std::lock_guard lock(queue_mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  thread_.join();
  read_ahead_.reset();  // its callback wakes this session: stopped before the rest goes
  if (oni_recording_) static_cast<OpenNIDeviceSource&>(*source_).stopOniRecording();
  if (closer_.joinable()) closer_.join();
  if (recorder_) recorder_->stop();
}

std::uint64_t TrackingSession::post(SessionCommand command) {
  std::uint64_t serial = 0;
  {
    std::lock_guard lock(queue_mutex_);
    queue_.push_back(std::move(command));
    serial = ++posted_;
  }
  queue_cv_.notify_all();
  return serial;
}

std::shared_ptr<const FrameResult> TrackingSession::latestResult() const {
  std::lock_guard lock(publish_mutex_);
  return latest_;
}

SessionStatus TrackingSession::status() const {
  std::lock_guard lock(publish_mutex_);
  SessionStatus status = status_;
  if (recorder_) {
    const BackgroundRecorder::Stats stats = recorder_->stats();
    status.recording_written = stats.written;
    status.recording_dropped = stats.dropped;
    status.recording_seconds = std::chrono::duration<double>(Clock::now() - recording_started_).count();
  } else if (status.recording) {
    status.recording_seconds = std::chrono::duration<double>(Clock::now() - recording_started_).count();
  }
  return status;
}

ParamSet TrackingSession::params() const {
  std::lock_guard lock(publish_mutex_);
  return published_params_;
}

TimingHistory TrackingSession::timings() const {
  std::lock_guard lock(publish_mutex_);
  return timings_;
}

bool TrackingSession::waitFor(std::uint64_t serial, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(publish_mutex_);
  return done_cv_.wait_for(lock, timeout, [&] { return status_.commands_done >= serial; });
}

void TrackingSession::run() {
  for (;;) {
    std::deque<SessionCommand> batch;
    std::uint64_t serial = 0;
    {
      std::unique_lock lock(queue_mutex_);
      // read_ahead_ belongs to this thread; its callback takes queue_mutex_
      // before notifying, so a frame queued after this check still wakes us.
      // Playing without one (a step or a wrap stopped it): start it now.
      queue_cv_.wait(lock, [this] {
        return stopping_ || !queue_.empty() || (playing_ && (!read_ahead_ || read_ahead_->ready()));
      });
      if (stopping_) return;
      batch.swap(queue_);
      serial = posted_;
    }
    if (!batch.empty()) {
      handleBatch(batch);
      {
        std::lock_guard lock(publish_mutex_);
        status_.commands_done = serial;
      }
      done_cv_.notify_all();
    }
    if (playing_) {
      try {
        advancePlayback();
      } catch (const std::exception& e) {
        setPlaying(false);
        reportError(e.what());
      }
    }
  }
}

// Commands of one batch are applied first and the frame they ask for is shown
// once: dragging the seek slider or a parameter slider posts a command per UI
// frame, and only the last position matters.
void TrackingSession::handleBatch(std::deque<SessionCommand>& batch) {
  for (const SessionCommand& command : batch) {
    try {
      handle(command);
    } catch (const std::exception& e) {
      reportError(e.what());
    }
  }
  try {
    showRequestedFrame();
  } catch (const std::exception& e) {
    setPlaying(false);
    reportError(e.what());
  }
}

void TrackingSession::handle(const SessionCommand& command) {
  std::visit(Overloaded{
                 [this](const command::Open& c) { openNamed(c.name); },
                 [this](const command::Play&) { setPlaying(true); },
                 [this](const command::Pause&) { setPlaying(false); },
                 [this](const command::TogglePlay&) { setPlaying(!playing_); },
                 [this](const command::Step& c) { stepBy(c.count); },
                 [this](const command::Seek& c) {
                   if (!recorded()) throw Error("cannot seek: the source is not a recording");
                   if (c.index < 0 || c.index > lastIndex())
                     throw Error("cannot seek to frame " + std::to_string(c.index) + ": the recording has frames 0 to " +
                                 std::to_string(lastIndex()));
                   requestFrame(c.index);
                 },
                 [this](const command::First&) {
                   if (recorded()) requestFrame(0);
                 },
                 [this](const command::Last&) {
                   if (recorded()) requestFrame(lastIndex());
                 },
                 [this](const command::SetParam& c) { setParam(c.key, c.value); },
                 [this](const command::LoadPreset& c) {
                   ParamSet loaded = params_;
                   loadPreset(c.file, loaded);  // checks everything before anything changes
                   const ParamSet before = std::exchange(params_, loaded);
                   paramsChanged(true, before);
                   setPlaying(!params_.playback.pause);
                   note("loaded preset " + c.file.string());
                 },
                 [this](const command::SavePreset& c) {
                   savePreset(c.file, params_);
                   note("saved preset " + c.file.string());
                 },
                 [this](const command::SetSpeed& c) { setParam("playback.speed", std::max(0.0, c.speed)); },
                 [this](const command::SetRepeat& c) { setParam("playback.repeat", c.repeat); },
                 [this](const command::StartRecording& c) { startRecording(c.folder); },
                 [this](const command::StopRecording&) { stopRecording(); },
             },
             command);
}

void TrackingSession::openNamed(const std::string& name) {
  // A recording just stopped is complete before anything is opened (it may
  // be the one opened).
  if (closer_.joinable()) closer_.join();
  // With the session's parameters (synthetic.*, device settings); throws
  // before anything changes, so the old source stays usable.
  auto source = openSource(name, params_);
  auto pipeline = std::make_unique<Pipeline>(params_, source->info().intrinsics);
  stopRecording();  // a recording holds one source's frames
  stopReadAhead();  // it reads the old source
  source_ = std::move(source);
  pipeline_ = std::move(pipeline);
  current_ = -1;
  current_timestamp_ = 0;
  next_sequential_ = 0;
  states_.clear();
  requested_ = 0;
  reprocess_ = false;
  {
    std::lock_guard lock(publish_mutex_);
    latest_.reset();
    timings_.clear();
    const SourceInfo& info = source_->info();
    status_.source_name = info.name;
    status_.source_description = info.description;
    status_.source_kind = info.kind;
    status_.can_record_oni = dynamic_cast<OpenNIDeviceSource*>(source_.get()) != nullptr;
    status_.source_notes = info.notes;
    status_.seekable = source_->seekable();
    status_.frame_count = info.frame_count;
    status_.frame_index = -1;
    status_.error.clear();
    status_.message = "opened " + info.name;
  }
  setPlaying(!params_.playback.pause);
}

void TrackingSession::setParam(const std::string& key, const ParamValue& value) {
  const ParamSet before = params_;
  ParamTable table(params_);
  table.set(key, value);  // checked: throws Error naming the key
  if (key == "playback.pause") setPlaying(!params_.playback.pause);
  paramsChanged(!isPlaybackKey(key), before);
}

void TrackingSession::paramsChanged(bool affects_result, const ParamSet& before) {
  if (read_ahead_) read_ahead_->setPlayback(readAheadPlayback());
  if (affects_result && pipeline_) {
    pipeline_->setParams(params_);
    // The kept states after the frame on show came from the old values. A
    // background model of another kind cannot continue an old one's state at
    // all (setParams() reset it): everything is rebuilt from frame 0.
    if (params_.background.method != before.background.method ||
        params_.background.median_frames != before.background.median_frames)
      states_.clear();
    else
      states_.dropAfter(current_);
    // While playing the next frame shows the change anyway.
    if (!playing_) reprocess_ = true;
  }
  std::lock_guard lock(publish_mutex_);
  published_params_ = params_;
  ++status_.params_version;
  status_.speed = params_.playback.speed;
  status_.repeat = params_.playback.repeat;
}

void TrackingSession::setPlaying(bool playing) {
  playing = playing && source_ != nullptr;
  if (playing && !playing_ && recorded() && current_ >= lastIndex() && !requested_) requestFrame(0);
  playing_ = playing;
  if (!playing_) {
    shown_times_.clear();
    if (recorded()) stopReadAhead();  // a live camera keeps being drained
  }
  std::lock_guard lock(publish_mutex_);
  if (params_.playback.pause == playing_) {
    params_.playback.pause = !playing_;
    published_params_ = params_;
    ++status_.params_version;
  }
  status_.playing = playing_;
  if (!playing_) status_.tracking_fps = 0;
}

void TrackingSession::stepBy(std::int64_t count) {
  if (!source_) throw Error("cannot step: no source is open");
  setPlaying(false);
  if (recorded()) {
    const std::int64_t from = requested_.value_or(current_);
    requestFrame(std::clamp<std::int64_t>(from + count, 0, lastIndex()));
    return;
  }
  if (count < 0) throw Error("cannot step back: " + source_->info().name + " is a live source");
  for (std::int64_t i = 0; i < count; ++i) showLiveFrame();
}

void TrackingSession::requestFrame(std::int64_t index) {
  requested_ = index;
  if (recorded()) stopReadAhead();  // what it read follows the old position
}

void TrackingSession::showRequestedFrame() {
  if (!source_) return;
  if (requested_) {
    const std::int64_t index = *requested_;
    requested_.reset();
    reprocess_ = false;
    showFrame(index);
  } else if (reprocess_) {
    reprocess_ = false;
    if (current_ >= 0 && recorded()) showFrame(current_);
  }
}

void TrackingSession::showFrame(std::int64_t index) {
  RecordedSource* rec = recorded();
  if (!rec) {
    showLiveFrame();
    return;
  }
  stopReadAhead();  // this thread reads the source now
  Frame frame;
  prepareStateFor(index);
  rec->seek(index);
  if (!rec->read(frame)) throw Error("could not read frame " + std::to_string(index) + " of " + rec->info().name);
  processAndPublish(frame);
}

bool TrackingSession::commandWaiting() const {
  std::lock_guard lock(queue_mutex_);
  return stopping_ || !queue_.empty();
}

// A live source's newest frame: the queued ones are older than what the
// camera sees now. Waits when none has arrived yet: at most kLiveFrameWait,
// and not past a new command (a stalled camera never holds up an open of
// another source, or the session's end).
void TrackingSession::showLiveFrame() {
  Prefetcher& camera = readAhead();
  std::optional<Frame> frame = camera.tryNext();
  while (frame) {
    std::optional<Frame> newer = camera.tryNext();
    if (!newer) break;
    frame = std::move(newer);
  }
  const auto give_up = Clock::now() + kLiveFrameWait;
  while (!frame && Clock::now() < give_up && !commandWaiting()) {
    frame = camera.nextFor(std::chrono::milliseconds(20));  // rethrows the camera's error once it ended
    if (!frame && camera.finished()) break;
  }
  if (frame) {
    processAndPublish(*frame);
  } else if (camera.finished()) {
    setPlaying(false);
    note(source_->info().name + " has no more frames");
  } else {
    note("no frame from " + source_->info().name + " yet");
  }
}

// The pipeline must hold the temporal state it had just before frame `index`
// on the first pass, so stepping back or re-processing gives the same result.
// It starts from the nearest kept state at or before `index` (or from where
// the pipeline is, when that is nearer, or from a reset at frame 0) and
// replays the frames in between, keeping their states as it goes. A replay
// uses the current parameters.
void TrackingSession::prepareStateFor(std::int64_t index) {
  if (index == next_sequential_) return;
  stopReadAhead();  // replaying reads the source here
  RecordedSource* rec = recorded();
  std::int64_t from = 0;
  const PipelineState* kept = states_.latestAtOrBefore(index, from);
  if (next_sequential_ < index && (!kept || from <= next_sequential_)) {
    from = next_sequential_;  // the pipeline is already on its way there
  } else if (kept) {
    pipeline_->restoreState(*kept);
  } else {
    pipeline_->reset();
    from = 0;
  }
  Frame frame;
  FrameResult scratch;
  for (std::int64_t i = from; i < index; ++i) {
    rec->seek(i);
    if (!rec->read(frame)) throw Error("could not read frame " + std::to_string(i) + " of " + rec->info().name);
    keepState(i);
    pipeline_->process(frame, scratch);
    ++frames_replayed_;
  }
  next_sequential_ = index;
}

// Recorded sources only: a live source never steps back.
void TrackingSession::keepState(std::int64_t index) {
  if (!recorded() || states_.contains(index) || !states_.wants(index, index)) return;
  states_.store(index, pipeline_->saveState(), index);
}

PlaybackParams TrackingSession::readAheadPlayback() const {
  PlaybackParams playback = params_.playback;
  playback.pause = false;  // a recording's read-ahead exists only while it plays
  return playback;
}

void TrackingSession::wakeUp() {
  { std::lock_guard lock(queue_mutex_); }  // run() is either before its check or waiting
  queue_cv_.notify_all();
}

// Started from the frame after the one on show (the first, after the last
// with repeat), paced from the frame on show.
Prefetcher& TrackingSession::readAhead() {
  if (read_ahead_) return *read_ahead_;
  std::optional<double> paced_after;
  std::size_t queue_size = kLiveQueue;
  if (RecordedSource* rec = recorded()) {
    const std::int64_t next = current_ + 1 > lastIndex() ? 0 : current_ + 1;
    rec->seek(next);
    if (current_ >= 0) paced_after = current_timestamp_;
    queue_size = kRecordedQueue;
  }
  read_ahead_ = std::make_unique<Prefetcher>(*source_, readAheadPlayback(), queue_size, [this] { wakeUp(); }, paced_after);
  return *read_ahead_;
}

void TrackingSession::stopReadAhead() { read_ahead_.reset(); }

// Shows the next frame the capture thread has ready; run() waits for one.
void TrackingSession::advancePlayback() {
  Prefetcher& frames = readAhead();
  std::optional<Frame> frame = frames.tryNext();  // throws the source's error
  if (!frame) {
    if (frames.finished()) {
      setPlaying(false);
      note(recorded() ? "end of " + source_->info().name : source_->info().name + " has no more frames");
    }
    return;
  }
  if (RecordedSource* rec = recorded(); rec && frame->index != next_sequential_) {
    // A wrap to the first frame (repeat), after which repeat may have been
    // switched off.
    if (frame->index < next_sequential_ && !params_.playback.repeat) {
      setPlaying(false);
      note("end of " + rec->info().name);
      return;
    }
    prepareStateFor(frame->index);  // stops the read-ahead: restarted after this frame
  }
  processAndPublish(*frame);
}

void TrackingSession::processAndPublish(const Frame& frame) {
  auto result = std::make_shared<FrameResult>();
  keepState(frame.index);
  pipeline_->process(frame, *result);
  recordShown(frame);
  current_ = frame.index;
  current_timestamp_ = frame.timestamp;
  next_sequential_ = current_ + 1;

  const auto now = Clock::now();
  shown_times_.push_back(now);
  while (!shown_times_.empty() && now - shown_times_.front() > std::chrono::seconds(1)) shown_times_.pop_front();

  std::lock_guard lock(publish_mutex_);
  timings_.push({result->index, result->times});
  latest_ = std::move(result);
  status_.frame_index = current_;
  status_.timestamp = current_timestamp_;
  ++status_.frames_processed;
  status_.tracking_fps = playing_ ? static_cast<double>(shown_times_.size()) : 0.0;
  status_.states_cached = states_.size();
  status_.state_bytes = states_.bytes();
  status_.frames_replayed = frames_replayed_;
}

void TrackingSession::startRecording(const std::filesystem::path& target) {
  if (!source_) throw Error("cannot record: no source is open");
  if (recorder_) throw Error("already recording to " + recorder_->folder().string() + "; stop that first");
  if (oni_recording_) throw Error("already recording to .oni; stop that first");
  if (target.empty()) throw Error("cannot record: no recording folder given");
  if (target.extension() == ".oni") {
    startOniRecording(target);
    return;
  }
  const std::filesystem::path& folder = target;
  const SourceInfo& info = source_->info();
  // The writer opens (and checks) the folder here; its thread does the rest.
  auto recorder = std::make_shared<BackgroundRecorder>(
      folder, RecordingHeader{info.name, info.intrinsics, info.fps, presetToJson(params_)});
  last_recorded_ = -1;
  std::lock_guard lock(publish_mutex_);
  recorder_ = std::move(recorder);
  recording_started_ = Clock::now();
  status_.recording = true;
  status_.recording_folder = folder.string();
  status_.recording_oni = false;
  status_.recording_written = status_.recording_dropped = 0;
  status_.recording_seconds = 0;
  status_.message = "recording to " + folder.string();
}

// OpenNI2's own recorder on the device's streams (the manual's
// startRecording); the preset in use goes beside it, FILE.oni.preset.json.
void TrackingSession::startOniRecording(const std::filesystem::path& file) {
  auto* device = dynamic_cast<OpenNIDeviceSource*>(source_.get());
  if (!device)
    throw Error("cannot record " + file.filename().string() + ": .oni files are written by OpenNI2 from an OpenNI2 "
                "device, and " + source_->info().name + " is not one; record to a folder instead");
  std::error_code ec;
  if (std::filesystem::exists(file, ec)) throw Error(file.string() + " exists; choose a new file");
  if (!file.parent_path().empty()) std::filesystem::create_directories(file.parent_path(), ec);
  const std::filesystem::path preset = file.string() + ".preset.json";
  savePreset(preset, params_);
  stopReadAhead();  // the capture thread reads the device's stream the recorder attaches to
  try {
    device->startOniRecording(file);
  } catch (...) {
    std::filesystem::remove(preset, ec);
    throw;
  }
  oni_recording_ = true;
  oni_frames_ = 0;
  std::lock_guard lock(publish_mutex_);
  recording_started_ = Clock::now();
  status_.recording = true;
  status_.recording_oni = true;
  status_.recording_folder = file.string();
  status_.recording_written = status_.recording_dropped = 0;
  status_.recording_seconds = 0;
  status_.message = "recording to " + file.string() + " (OpenNI2), preset in " + preset.filename().string();
}

void TrackingSession::stopRecording() {
  if (oni_recording_) {
    stopReadAhead();
    static_cast<OpenNIDeviceSource&>(*source_).stopOniRecording();
    oni_recording_ = false;
    std::lock_guard lock(publish_mutex_);
    status_.recording = false;
    status_.recording_seconds = std::chrono::duration<double>(Clock::now() - recording_started_).count();
    status_.message = "recorded " + status_.recording_folder + " (OpenNI2; " + std::to_string(oni_frames_) +
                      " frames shown while recording)";
    return;
  }
  std::shared_ptr<BackgroundRecorder> recorder;
  {
    std::lock_guard lock(publish_mutex_);
    if (!recorder_) return;
    recorder = std::move(recorder_);
    status_.recording = false;
    status_.recording_seconds = std::chrono::duration<double>(Clock::now() - recording_started_).count();
  }
  if (closer_.joinable()) closer_.join();  // the previous recording's close, long done
  closer_ = std::thread([this, recorder] {
    const BackgroundRecorder::Stats stats = recorder->stop();
    std::lock_guard lock(publish_mutex_);
    status_.recording_written = stats.written;
    status_.recording_dropped = stats.dropped;
    std::string text = "recorded " + std::to_string(stats.written) + " frames to " + recorder->folder().string();
    if (stats.dropped > 0) text += " (" + std::to_string(stats.dropped) + " dropped: the disk could not keep up)";
    status_.message = text;
    if (!stats.error.empty()) {
      status_.error = "recording stopped early: " + stats.error + " (the frames written before are kept)";
      ++status_.error_count;
    }
  });
}

// Every new frame on show goes to the recorder without waiting: when the
// writer is behind, the frame is dropped and counted.
void TrackingSession::recordShown(const Frame& frame) {
  if (oni_recording_) {
    std::lock_guard lock(publish_mutex_);
    status_.recording_written = ++oni_frames_;
    return;
  }
  if (!recorder_ || frame.index == last_recorded_) return;
  recorder_->record(frame);
  last_recorded_ = frame.index;
  if (!recorder_->stats().error.empty()) stopRecording();  // a write error: closes and reports it
}

void TrackingSession::reportError(const std::string& message) {
  std::lock_guard lock(publish_mutex_);
  status_.error = message;
  ++status_.error_count;
}

void TrackingSession::note(const std::string& message) {
  std::lock_guard lock(publish_mutex_);
  status_.message = message;
}

std::int64_t TrackingSession::lastIndex() const {
  const RecordedSource* rec = recorded();
  return rec ? rec->frameCount() - 1 : -1;
}

RecordedSource* TrackingSession::recorded() const {
  if (!source_ || !source_->seekable()) return nullptr;
  return static_cast<RecordedSource*>(source_.get());
}

}  // namespace opensf
