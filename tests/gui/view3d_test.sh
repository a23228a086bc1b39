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

printf 'view3d colour rainbow\n' >"$TMP/bad.script"
if "$WORKBENCH" --script "$TMP/bad.script" >"$TMP/out" 2>"$TMP/err"; then fail "a bad view3d option was accepted"; fi
grep -q "bad.script:1: 'view3d' takes colour depth|user or limits on|off" "$TMP/err" || fail "bad option message: $(cat "$TMP/err")"
finish
