#pragma once
// Recording from the workbench (any source, key R): start/stop, the target
// folder (a new folder under a project recordings folder, named by source and
// time), elapsed time, frames written and dropped. The session records on a
// writer thread, so neither the UI nor tracking waits for the disk; the
// parameters in use go into the recording's recording.json. From an OpenNI2
// device the target may instead be a .oni file, written by OpenNI2's own
// recorder, with the preset beside it (FILE.oni.preset.json).
#include <filesystem>
#include <string>

#include "ui/panel.h"

namespace opensf::ui {

class RecorderPanel final : public Panel {
 public:
  RecorderPanel();
  // Starts a recording into a new folder, or stops the one running (key R).
  void toggle(UiContext& ctx);

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  // A new folder (or, with `extension` ".oni", file) named by source and time.
  std::filesystem::path newTarget(const SessionStatus& status, const std::string& extension) const;

  std::string parent_;  // the project's recordings folder
  bool oni_ = false;    // target: .oni (offered for OpenNI2 devices only)
};

}  // namespace opensf::ui
