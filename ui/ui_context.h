#pragma once
// What every panel sees during one UI frame: the session to post commands
// to, and this frame's snapshots (taken once, so all panels agree).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "core/pipeline/frame_result.h"
#include "core/session/tracking_session.h"
#include "ui/panels/image_view.h"

namespace opensf::ui {

// The one-line message at the bottom of the window (key feedback, notes).
class StatusLine {
 public:
  // Errors also go to stderr, so a run under a script or a test logs them.
  void show(std::string text, bool is_error = false) {
    if (is_error) std::fprintf(stderr, "opensf-workbench: %s\n", text.c_str());
    text_ = std::move(text);
    is_error_ = is_error;
  }
  const std::string& text() const { return text_; }
  bool isError() const { return is_error_; }

 private:
  std::string text_;
  bool is_error_ = false;
};

struct UiContext {
  TrackingSession& session;
  std::shared_ptr<const FrameResult> result;  // may be null: nothing shown yet
  SessionStatus status;
  std::filesystem::path shader_dir;
  StatusLine& status_line;
  FrameImages& images;        // per-result images the panels share
  double ui_frame_ms = 0;     // mean UI frame time over the last second
  bool reset_layout = false;  // place every window at its default this frame
};

}  // namespace opensf::ui
