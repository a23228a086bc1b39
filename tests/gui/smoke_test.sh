#!/usr/bin/env bash
# The workbench opens a recording, processes 3 frames, saves a non-blank
# screenshot and had every panel on screen.
source "$(dirname "$0")/gui_common.sh"
need_display
need_real_frames

"$WORKBENCH" "$REAL" --screenshot "$TMP/out.png" --frames 3 --size 1280x800 --list-windows \
  >"$TMP/stdout" 2>"$TMP/stderr" || fail "exit status $? ($(cat "$TMP/stderr"))"
check_png "$TMP/out.png" 1280 800
for title in Source Recorder Parameters Depth Segmentation Geodesic Features "3D View" Timing "Ground truth" Help Playback; do
  grep -qx "window: $title" "$TMP/stdout" || fail "window '$title' was not drawn: $(tr '\n' '|' <"$TMP/stdout")"
done
finish
