#!/usr/bin/env bash
# What can go wrong at start does not crash the window: the default source
# (synthetic:demo) while it is not built, and a missing shaders folder.
source "$(dirname "$0")/gui_common.sh"
need_display

"$WORKBENCH" --screenshot "$TMP/default.png" --state-file "$TMP/state.json" --size 800x600 >"$TMP/out" 2>"$TMP/err" \
  || fail "no source: exit status $? ($(cat "$TMP/err"))"
check_png "$TMP/default.png" 800 600
# Until the synthetic scene lands the window shows why nothing plays; after, a frame.
grep -q 'not built yet\|"frame":0' "$TMP/state.json" || fail "default source: $(cat "$TMP/state.json")"

mkdir -p "$TMP/no-shaders"
"$WORKBENCH" --shaders "$TMP/no-shaders" --screenshot "$TMP/noshader.png" --size 800x600 >"$TMP/out" 2>"$TMP/err" \
  || fail "missing shaders: exit status $? ($(cat "$TMP/err"))"
check_png "$TMP/noshader.png" 800 600
grep -q "no-shaders/fullscreen.vert is missing" "$TMP/err" || fail "missing shader not named: $(cat "$TMP/err")"

# The layout lives in the user's config dir: a panel hidden there stays
# hidden, and the file is rewritten with it at exit.
mkdir -p "$XDG_CONFIG_HOME/opensf"
printf '[OpenSF][Panels]\nHelp=0\n' >"$XDG_CONFIG_HOME/opensf/workbench.ini"
"$WORKBENCH" --screenshot "$TMP/layout.png" --size 800x600 --list-windows >"$TMP/out" 2>"$TMP/err" \
  || fail "layout: exit status $? ($(cat "$TMP/err"))"
grep -qx "window: Help" "$TMP/out" && fail "Help was hidden in the saved layout but drawn"
grep -qx "window: Depth" "$TMP/out" || fail "Depth not drawn: $(cat "$TMP/out")"
grep -qx "Help=0" "$XDG_CONFIG_HOME/opensf/workbench.ini" || fail "layout not saved: $(cat "$XDG_CONFIG_HOME/opensf/workbench.ini")"
[ -e workbench.ini ] || [ -e imgui.ini ] && fail "a layout file was written to the working directory"

# Reset layout (the View menu's, here from a script): a hidden window is shown
# again and a moved one goes back to its default place; the file says so at exit.
printf '[Window][Depth]\nPos=500,400\nSize=200,150\n\n[OpenSF][Panels]\nHelp=0\n' \
  >"$XDG_CONFIG_HOME/opensf/workbench.ini"
printf 'layout reset\nwait 2\nquit\n' >"$TMP/reset.script"
"$WORKBENCH" synthetic:demo --script "$TMP/reset.script" --size 800x600 --list-windows >"$TMP/out" 2>"$TMP/err" \
  || fail "layout reset: exit status $? ($(cat "$TMP/err"))"
grep -qx "window: Help" "$TMP/out" || fail "Help not drawn after reset layout: $(cat "$TMP/out")"
ini=$(cat "$XDG_CONFIG_HOME/opensf/workbench.ini")
grep -qx "Help=1" <<<"$ini" || fail "reset layout not saved (Help): $ini"
depth_pos=$(awk '/^\[Window\]\[Depth\]/{w=1; next} /^\[/{w=0} w && /^Pos=/{print; exit}' <<<"$ini")
[ -n "$depth_pos" ] && [ "$depth_pos" != "Pos=500,400" ] || fail "Depth not back at its default place: '$depth_pos'"

# A missing device and a bad file: a message in the window's status line (and
# on stderr), and the app stays usable: the next open works.
printf 'open openni:7\nexpect error openni\nopen %s\nexpect error does not exist\nopen synthetic:demo\nstep 2\nexpect frame 2\nquit\n' \
  "$TMP/no-such-recording" >"$TMP/bad.script"
"$WORKBENCH" --script "$TMP/bad.script" --size 800x600 --state-file "$TMP/state.json" >"$TMP/out" 2>"$TMP/err" \
  || fail "bad source then a good one: exit status $? ($(cat "$TMP/err"))"
grep -q "opensf-workbench: .*openni" "$TMP/err" || fail "missing device not reported: $(cat "$TMP/err")"
grep -q "opensf-workbench: .*does not exist" "$TMP/err" || fail "bad file not reported: $(cat "$TMP/err")"
grep -q '"frame":2' "$TMP/state.json" || fail "not usable after the errors: $(cat "$TMP/state.json")"
finish
