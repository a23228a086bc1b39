#!/usr/bin/env bash
# A script drives the session like the buttons do; expectations that hold
# pass, one that does not fails the run naming its line, and a bad line is
# refused before the window opens.
source "$(dirname "$0")/gui_common.sh"
need_display
need_real_frames

cat >"$TMP/ok.script" <<SCRIPT
open $REAL
step 3
expect frame 3
step -1
expect frame 2        # stepping back restores the kept state before frame 2
set segmentation.threshold=0.2
expect param segmentation.threshold 0.2
open /no/such/source
expect error does not exist
expect frame 2        # a bad name leaves the open source usable
seek 5
expect frame 5
screenshot $TMP/script.png
quit
SCRIPT
"$WORKBENCH" --script "$TMP/ok.script" --size 800x600 >"$TMP/out" 2>"$TMP/err" \
  || fail "good script: exit status $? ($(cat "$TMP/err"))"
check_png "$TMP/script.png" 800 600

printf 'open %s\nstep 1\nexpect frame 4\nquit\n' "$REAL" >"$TMP/wrong.script"
if "$WORKBENCH" --script "$TMP/wrong.script" --size 800x600 >"$TMP/out" 2>"$TMP/err"; then
  fail "a false expectation passed"
fi
grep -q "wrong.script:3: expected frame 4, frame 1 is on show" "$TMP/err" || fail "false expectation message: $(cat "$TMP/err")"

printf 'step 2\nfly away\n' >"$TMP/bad.script"
if "$WORKBENCH" --script "$TMP/bad.script" >"$TMP/out" 2>"$TMP/err"; then fail "a bad line was accepted"; fi
grep -q "bad.script:2: unknown command 'fly'" "$TMP/err" || fail "bad line message: $(cat "$TMP/err")"
finish
