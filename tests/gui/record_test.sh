#!/usr/bin/env bash
# Recording from the workbench: a script starts a recording on the synthetic
# scene, shows a few new frames, stops, and opens what it wrote; the folder
# is a complete recording with the parameters in use in its recording.json.
source "$(dirname "$0")/gui_common.sh"
need_display

cat >"$TMP/rec.script" <<SCRIPT
open synthetic:wave_right
set segmentation.threshold=0.2
record start $TMP/rec
step 1
step 1
step 1
step 1
record stop
open $TMP/rec
expect frame 0
last
expect frame 3        # four frames shown after the start, four recorded
screenshot $TMP/rec.png
quit
SCRIPT
"$WORKBENCH" --script "$TMP/rec.script" --size 1280x800 >"$TMP/out" 2>"$TMP/err" \
  || fail "record script: exit status $? ($(cat "$TMP/err"))"
check_png "$TMP/rec.png" 1280 800
[ "$(wc -l <"$TMP/rec/frames.jsonl")" -eq 4 ] || fail "frames.jsonl: $(cat "$TMP/rec/frames.jsonl")"
grep -q '"complete": *true' "$TMP/rec/recording.json" || fail "recording not closed: $(cat "$TMP/rec/recording.json")"
grep -q '"segmentation.threshold": *0.2' "$TMP/rec/recording.json" || fail "the preset in use is not in recording.json: $(cat "$TMP/rec/recording.json")"

printf 'open synthetic:demo\nrecord start %s\nexpect error not empty\nquit\n' "$TMP" >"$TMP/bad.script"
"$WORKBENCH" --script "$TMP/bad.script" --size 800x600 >"$TMP/out" 2>"$TMP/err" \
  || fail "a non-empty folder: exit status $? ($(cat "$TMP/err"))"
finish
