#!/usr/bin/env bash
# Real key presses (xdotool through the X server) reach the session: Right,
# Left, Shift+Right, Home, R (record), Space, Ctrl+Q. The app reports its frame index in
# --state-file, which this polls.
source "$(dirname "$0")/gui_common.sh"
need_display
need_real_frames
command -v xdotool >/dev/null || skip "xdotool is not installed"

# From $TMP: the recorder's default folder is recordings/ in the current directory.
(cd "$TMP" && exec "$WORKBENCH" "$REAL" --paused --state-file "$TMP/state.json" --size 1024x700) >"$TMP/out" 2>"$TMP/err" &
app=$!

# wait_for PATTERN: the state file matches within 20 s.
wait_for() {
  for _ in $(seq 200); do
    grep -q "$1" "$TMP/state.json" 2>/dev/null && return 0
    kill -0 "$app" 2>/dev/null || { fail "the workbench exited early: $(cat "$TMP/err")"; return 1; }
    sleep 0.1
  done
  fail "state never matched '$1': $(cat "$TMP/state.json" 2>/dev/null)"
  return 1
}

if wait_for '"frame":0'; then
  window=$(xdotool search --sync --onlyvisible --name '^OpenSF Workbench$' | head -1)
  xdotool windowfocus --sync "$window" 2>/dev/null || xdotool windowfocus "$window"
  xdotool key Right Right && wait_for '"frame":2'
  xdotool key Left && wait_for '"frame":1'
  xdotool key shift+Right && wait_for '"frame":5'
  xdotool key Home && wait_for '"frame":0'
  xdotool key r && wait_for '"recording":true'
  xdotool key Right && wait_for '"frame":1'
  xdotool key Right && wait_for '"frame":2'
  xdotool key r && wait_for '"recording":false'
  xdotool key Home && wait_for '"frame":0'
  xdotool key space && wait_for '"frame":5,"frames_processed"'   # plays to the end
  wait_for '"playing":false'
  xdotool key ctrl+q
fi
for _ in $(seq 100); do kill -0 "$app" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$app" 2>/dev/null; then
  fail "Ctrl+Q did not quit"
  kill "$app"
fi
wait "$app" || fail "exit status $? ($(cat "$TMP/err"))"
recorded=$(ls -d "$TMP"/recordings/*/ 2>/dev/null | head -1)
[ -n "$recorded" ] || fail "R made no recording under $TMP/recordings"
[ -n "$recorded" ] && { [ "$(wc -l <"$recorded/frames.jsonl")" -eq 2 ] || fail "expected frames 1 and 2 recorded: $(cat "$recorded/frames.jsonl")"; }
finish
