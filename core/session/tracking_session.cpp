#include "core/session/tracking_session.h"

#include <algorithm>
#include <exception>
#include <utility>

#include "core/params/preset.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"

namespace opensf {
namespace {

// Falling further behind than this (a slow frame, a debugger stop) restarts
// the pacing clock instead of racing through frames to catch up.
constexpr auto kMaxLag = std::chrono::milliseconds(250);
// Gaps between timestamps outside (0, kMaxGap] seconds are not trusted for
// pacing; 1/fps is used instead.
constexpr double kMaxGap = 5.0;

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
      const auto ready = [this] { return stopping_ || !queue_.empty(); };
      if (const auto due = nextDue())
        queue_cv_.wait_until(lock, *due, ready);
      else
        queue_cv_.wait(lock, ready);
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
  source_ = std::move(source);
  pipeline_ = std::move(pipeline);
  current_ = -1;
  current_timestamp_ = 0;
  next_sequential_ = 0;
  states_.clear();
  prefetched_.reset();
  requested_ = 0;
  reprocess_ = false;
  {
    std::lock_guard lock(publish_mutex_);
    latest_.reset();
    timings_.clear();
    const SourceInfo& info = source_->info();
    status_.source_name = info.name;
    status_.source_description = info.description;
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
  last_due_ = Clock::now();
  if (!playing_) shown_times_.clear();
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
  for (std::int64_t i = 0; i < count; ++i) showFrame(current_ + 1);
}

void TrackingSession::requestFrame(std::int64_t index) {
  requested_ = index;
  prefetched_.reset();
  last_due_ = Clock::now();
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
  Frame frame;
  if (RecordedSource* rec = recorded()) {
    prepareStateFor(index);
    rec->seek(index);
    if (!rec->read(frame)) throw Error("could not read frame " + std::to_string(index) + " of " + rec->info().name);
  } else if (!source_->read(frame)) {
    setPlaying(false);
    note(source_->info().name + " has no more frames");
    return;
  }
  processAndPublish(frame);
}

// The pipeline must hold the temporal state it had just before frame `index`
// on the first pass, so stepping back or re-processing gives the same result.
// It starts from the nearest kept state at or before `index` (or from where
// the pipeline is, when that is nearer, or from a reset at frame 0) and
// replays the frames in between, keeping their states as it goes. A replay
// uses the current parameters.
void TrackingSession::prepareStateFor(std::int64_t index) {
  if (index == next_sequential_) return;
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

bool TrackingSession::prefetchNext() {
  if (prefetched_) return true;
  Frame frame;
  if (RecordedSource* rec = recorded()) {
    std::int64_t next = current_ + 1;
    if (next > lastIndex()) {
      if (!params_.playback.repeat) return false;
      next = 0;
    }
    prepareStateFor(next);
    rec->seek(next);
    if (!rec->read(frame)) return false;
  } else if (!source_->read(frame)) {
    return false;
  }
  prefetched_ = std::move(frame);
  return true;
}

std::optional<TrackingSession::Clock::time_point> TrackingSession::nextDue() const {
  if (!playing_) return std::nullopt;
  if (!prefetched_ || params_.playback.speed <= 0) return Clock::now();
  double gap = prefetched_->timestamp - current_timestamp_;
  if (gap <= 0 || gap > kMaxGap) gap = 1.0 / std::max(1.0, source_->info().fps);
  const auto wait = std::chrono::duration<double>(gap / params_.playback.speed);
  return last_due_ + std::chrono::duration_cast<Clock::duration>(wait);
}

void TrackingSession::advancePlayback() {
  if (!prefetchNext()) {
    setPlaying(false);
    note("end of " + source_->info().name);
    return;
  }
  const auto due = *nextDue();
  const auto now = Clock::now();
  if (now < due) return;  // run() sleeps until then, or until a command arrives
  Frame frame = std::move(*prefetched_);
  prefetched_.reset();
  processAndPublish(frame);
  last_due_ = (now - due > kMaxLag) ? now : due;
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
  last_due_ = now;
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

void TrackingSession::startRecording(const std::filesystem::path& folder) {
  if (!source_) throw Error("cannot record: no source is open");
  if (recorder_) throw Error("already recording to " + recorder_->folder().string() + "; stop that first");
  if (folder.empty()) throw Error("cannot record: no recording folder given");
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
  status_.recording_written = status_.recording_dropped = 0;
  status_.recording_seconds = 0;
  status_.message = "recording to " + folder.string();
}

void TrackingSession::stopRecording() {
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
