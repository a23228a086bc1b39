#!/usr/bin/env bash
# The 3D view's controls through the script: colouring by user and the
# joint-angle limits change the view's pixels, switching both back gives the
# first picture again (the same frame renders the same), and a bad option is
# refused.
source "$(dirname "$0")/gui_common.sh"
need_display

cat >"$TMP/view.script" <<SCRIPT
open synthetic:wave_right
seek 120
wait 3
screenshot $TMP/depth.png
view3d colour user
screenshot $TMP/user.png
view3d limits on
screenshot $TMP/limits.png
view3d colour depth
view3d limits off
screenshot $TMP/again.png
quit
SCRIPT
"$WORKBENCH" --script "$TMP/view.script" --size 1280x800 >"$TMP/out" 2>"$TMP/err" \
  || fail "exit status $? ($(cat "$TMP/err"))"
# The 3D view's image in the default layout at 1280x800 (right column, top).
VIEW="995 75 280 190"
changed() { "$PNG_STATS" diff "$1" "$2" $VIEW; }
n=$(changed "$TMP/depth.png" "$TMP/user.png") || fail "diff"
[ "${n:-0}" -gt 3000 ] || fail "colour by user changed only ${n:-?} pixels of the 3D view"
n=$(changed "$TMP/user.png" "$TMP/limits.png") || fail "diff"
[ "${n:-0}" -gt 40 ] || fail "the joint limits changed only ${n:-?} pixels of the 3D view"
n=$(changed "$TMP/depth.png" "$TMP/again.png") || fail "diff"
[ "${n:-1}" -eq 0 ] || fail "both options off again: $n pixels differ from the first picture"

# A source opened from the window is shown as when given on the command line:
# the depth range fitted and the 3D view aimed at its first frame (they kept
# the synthetic scene's range and aim, a dark red silhouette).
DEPTH="380 70 290 215"
cat >"$TMP/reopen.script" <<SCRIPT
open synthetic:wave_right
step 5
open $REAL
step 2
wait 3
screenshot $TMP/reopened.png
quit
SCRIPT
cat >"$TMP/direct.script" <<SCRIPT
step 2
wait 3
screenshot $TMP/direct.png
quit
SCRIPT
if [ -d "${REAL:-}" ]; then
  "$WORKBENCH" --script "$TMP/reopen.script" --size 1280x800 >"$TMP/out" 2>"$TMP/err" || fail "reopen: exit status $? ($(cat "$TMP/err"))"
  "$WORKBENCH" "$REAL" --paused --script "$TMP/direct.script" --size 1280x800 >"$TMP/out" 2>"$TMP/err" \
    || fail "direct: exit status $? ($(cat "$TMP/err"))"
  n=$("$PNG_STATS" diff "$TMP/reopened.png" "$TMP/direct.png" $DEPTH) || fail "diff"
  [ "${n:-1}" -eq 0 ] || fail "the depth view after opening a source differs from the source opened directly ($n pixels)"
  n=$("$PNG_STATS" diff "$TMP/reopened.png" "$TMP/direct.png" $VIEW) || fail "diff"
  [ "${n:-1}" -eq 0 ] || fail "the 3D view after opening a source is not aimed as for the source opened directly ($n pixels)"
fi

printf 'view3d colour rainbow\n' >"$TMP/bad.script"
if "$WORKBENCH" --script "$TMP/bad.script" >"$TMP/out" 2>"$TMP/err"; then fail "a bad view3d option was accepted"; fi
grep -q "bad.script:1: 'view3d' takes colour depth|user or limits on|off" "$TMP/err" || fail "bad option message: $(cat "$TMP/err")"
finish
