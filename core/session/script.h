#pragma once
// The workbench's script language: one command per line, '#' starts a
// comment. Scripts drive the same TrackingSession commands the buttons and
// keys post, so a script run is a reproducible UI session (and a GUI test).
//
//   open NAME              open a source (folder, FILE.png, synthetic:demo, ...)
//   play | pause           start / stop playback
//   step N                 N frames forward (negative: back)
//   seek I | first | last  go to frame I / the first / the last frame
//   speed X                playback speed (0: as fast as possible)
//   repeat on|off
//   set KEY=VALUE          set a parameter, checked like --set
//   preset load|save FILE
//   record start FOLDER    record every new frame shown into a new folder
//   record stop            (an open after it sees every frame written)
//   wait N | wait Nms      N UI frames / N milliseconds
//   screenshot FILE        save the window as PNG
//   layout reset           every window back to its default place, size and visibility
//   view3d colour depth|user   the 3D view's point colours
//   view3d limits on|off       the 3D view's joint-angle limits
//   expect frame I         fail unless frame I is on show
//   expect param KEY VALUE fail unless the parameter has that value
//   expect error TEXT      fail unless the latest error contains TEXT
//   quit                   exit (status 0)
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/session/session_command.h"

namespace opensf {

class TrackingSession;

struct ScriptStep {
  enum class Kind {
    Command, WaitFrames, WaitTime, Screenshot, ResetLayout, ViewOption, ExpectFrame, ExpectParam, ExpectError, Quit
  };
  Kind kind = Kind::Command;
  int line = 0;  // 1-based, for messages
  SessionCommand command;             // Command
  std::int64_t number = 0;            // WaitFrames, WaitTime (ms), ExpectFrame, ViewOption's value
  std::string text;                   // Screenshot file, ExpectParam key, ExpectError text, ViewOption's name
  ParamValue value;                   // ExpectParam
};

// Parses a whole script; throws Error "ORIGIN:LINE: ..." for the first bad line.
std::vector<ScriptStep> parseScript(std::string_view text, const std::string& origin);
std::vector<ScriptStep> loadScript(const std::filesystem::path& file);

// What a script needs from the application besides the session.
class ScriptHost {
 public:
  virtual ~ScriptHost() = default;
  virtual void requestScreenshot(const std::filesystem::path& file) = 0;
  // The View menu's "Reset layout" (hosts without windows ignore it).
  virtual void requestLayoutReset() {}
  // A view's display option: "colour" (0 depth, 1 user), "limits" (0/1).
  virtual void setViewOption(const std::string& /*option*/, int /*value*/) {}
};

// Runs a parsed script, one update() per UI frame. It never blocks: a line
// that must wait (for the session to handle a command, for frames or time)
// makes update() return and is looked at again on the next frame.
class ScriptRunner {
 public:
  ScriptRunner(std::vector<ScriptStep> steps, std::string origin);

  void update(TrackingSession& session, ScriptHost& host);
  bool finished() const { return failed() || quit_ || next_ >= steps_.size(); }
  bool quitRequested() const { return quit_; }
  bool failed() const { return !failure_.empty(); }
  const std::string& failure() const { return failure_; }  // "ORIGIN:LINE: ..."

 private:
  bool ready(const TrackingSession& session);
  void execute(const ScriptStep& step, TrackingSession& session, ScriptHost& host);
  void fail(const ScriptStep& step, const std::string& message);

  std::vector<ScriptStep> steps_;
  std::string origin_;
  std::size_t next_ = 0;
  std::uint64_t awaited_serial_ = 0;
  std::int64_t frames_to_wait_ = 0;
  std::optional<std::chrono::steady_clock::time_point> wait_until_;
  bool quit_ = false;
  std::string failure_;
};

}  // namespace opensf
