#pragma once
#include "core/params/param.h"

namespace opensf {

// Playback of recorded sources (the manual's InputPlayerONI setters), used by
// the workbench's TrackingSession.
struct PlaybackParams {
  double speed = 1.0;
  bool repeat = false;
  bool pause = false;

  void visit(const ParamVisitor& v) {
    v({.key = "playback.speed", .label = "Speed", .unit = "x",
       .doc = "Playback speed of a recording: <= 0 as fast as possible, > 1 fast forward, "
              "between 0 and 1 slow motion; paced by the recording's own timestamps.",
       .min = 0.0, .max = 8.0, .step = 0.25, .manual = "setPlaybackSpeed"},
      &speed);
    v({.key = "playback.repeat", .label = "Repeat",
       .doc = "Start again from the first frame when the end of a recording is reached.",
       .manual = "setRepeat"},
      &repeat);
    v({.key = "playback.pause", .label = "Pause",
       .doc = "Hold the current frame of a recording.", .manual = "setPauseMode"},
      &pause);
  }
};

}  // namespace opensf
