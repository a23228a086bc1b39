#pragma once
// Helpers for the tracking-session tests (test_session, test_session_state).
#include <chrono>

#include <gtest/gtest.h>

#include "core/session/tracking_session.h"

namespace opensf::test {

// Posts `command` and waits until the session has handled it (30 s at most:
// the ASan build on two busy cores is slow).
inline SessionStatus run(TrackingSession& session, SessionCommand command) {
  EXPECT_TRUE(session.waitFor(session.post(std::move(command)), std::chrono::seconds(30)));
  return session.status();
}

// Playback paused: the tests step the session themselves.
inline ParamSet pausedParams() {
  ParamSet params;
  params.playback.pause = true;
  return params;
}

}  // namespace opensf::test
