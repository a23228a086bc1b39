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
finish
