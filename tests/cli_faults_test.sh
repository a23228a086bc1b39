#!/usr/bin/env bash
# Faults through the whole `opensf record` (issue 8): kill -9 mid-recording,
# a camera unplugged mid-stream, a full disk. Each leaves a recording that
# opens and says what happened; errors are one line on stderr, exit 1.
# Usage: cli_faults_test.sh OPENSF
set -u
OPENSF=$1
TMP=$(mktemp -d)
DISK=$TMP/disk
cleanup() { mountpoint -q "$DISK" 2>/dev/null && umount -l "$DISK"; rm -rf "$TMP"; }
trap cleanup EXIT
failures=0 passed=0
ok() { passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failures=$((failures + 1)); }
SMALL=(--set synthetic.resolution=320x240)

# field JSON_FILE EXPR: a value from a JSON file (python3 is in the base system).
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }

# expect_fail DESCRIPTION TEXT CMD...: exit 1 and exactly one stderr line containing TEXT
expect_fail() {
  local what=$1 text=$2; shift 2
  "$@" >"$TMP/out" 2>"$TMP/err"
  local status=$?
  if [ "$status" -ne 1 ]; then bad "$what: exit $status, expected 1 ($(cat "$TMP/err"))"; return 1; fi
  local lines
  # (the notice that a live source records until Ctrl-C is not an error)
  lines=$(grep -v '^libpng' "$TMP/err" | grep -vc 'recording a live source until Ctrl-C')
  if [ "$lines" -ne 1 ]; then bad "$what: $lines lines on stderr: $(cat "$TMP/err")"; return 1; fi
  if ! grep -q -- "$text" "$TMP/err"; then bad "$what: stderr lacks '$text': $(cat "$TMP/err")"; return 1; fi
  ok
}

# 1. kill -9 while recording a live camera: the folder opens, says it was
# interrupted, and every frame it lists reads (tracking it reads them all).
"$OPENSF" record --input live:synthetic --out "$TMP/killed" "${SMALL[@]}" >/dev/null 2>"$TMP/err" &
pid=$!
for _ in $(seq 1 600); do
  [ -f "$TMP/killed/frames.jsonl" ] && [ "$(wc -l <"$TMP/killed/frames.jsonl")" -ge 5 ] && break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
if "$OPENSF" info "$TMP/killed" --format json >"$TMP/info.json" 2>"$TMP/err"; then
  n=$(field "$TMP/info.json" "d['frame_count']")
  [ "$n" -ge 5 ] && ok || bad "kill -9: only $n frames readable"
  field "$TMP/info.json" "' '.join(d['notes'])" | grep -q "interrupted" && ok || bad "kill -9: no note says interrupted"
  if "$OPENSF" track --input "$TMP/killed" >"$TMP/out" 2>"$TMP/err"; then
    [ "$(grep -c '^frame' "$TMP/out")" -eq "$n" ] && ok || bad "kill -9: tracked $(grep -c '^frame' "$TMP/out") of $n frames"
  else
    bad "kill -9: tracking the killed recording failed: $(cat "$TMP/err")"
  fi
else
  bad "kill -9: the killed recording does not open: $(cat "$TMP/err")"
fi

# 2. A camera unplugged after 5 frames: the recording keeps all 5 and says so.
if expect_fail "record an unplugged camera" "unplugged after 5 frames" \
    "$OPENSF" record --input unplug:5:synthetic --out "$TMP/unplugged" "${SMALL[@]}"; then
  grep -q "keeps what came before" "$TMP/err" || bad "unplugged: the message does not say the recording is kept: $(cat "$TMP/err")"
  grep -q "recorded 5 frames" "$TMP/out" || bad "unplugged: stdout says: $(cat "$TMP/out")"
  "$OPENSF" info "$TMP/unplugged" --format json >"$TMP/info.json" 2>"$TMP/err" || bad "unplugged: does not open: $(cat "$TMP/err")"
  [ "$(field "$TMP/info.json" "d['frame_count']")" = 5 ] && ok || bad "unplugged: recording is not 5 frames"
fi
expect_fail "track an unplugged camera" "unplugged after 3 frames" "$OPENSF" track --input unplug:3:synthetic "${SMALL[@]}"
expect_fail "bad unplug name" "unplug:N:SOURCE" "$OPENSF" info unplug:many:synthetic

# 3. A full disk (a 1 MB tmpfs; needs root): recording stops with one line
# naming the cause, and what was written opens.
mkdir -p "$DISK"
if [ "$(id -u)" -ne 0 ]; then
  echo "skipped the full-disk check: mounting a tmpfs needs root"
elif ! mount -t tmpfs -o size=1m tmpfs "$DISK" 2>"$TMP/err"; then
  echo "skipped the full-disk check: mount -t tmpfs failed: $(cat "$TMP/err")"
elif expect_fail "record onto a full disk" "No space left on device" \
    "$OPENSF" record --input synthetic:walk --out "$DISK/rec" "${SMALL[@]}"; then
  grep -q "recording stopped early" "$TMP/err" || bad "full disk: message: $(cat "$TMP/err")"
  written=$(sed -n 's/^recorded \([0-9]*\) frames.*/\1/p' "$TMP/out")
  if "$OPENSF" info "$DISK/rec" --format json >"$TMP/info.json" 2>"$TMP/err"; then
    n=$(field "$TMP/info.json" "d['frame_count']")
    [ -n "$written" ] && [ "$written" -gt 0 ] && [ "$n" -ge "$written" ] && ok \
      || bad "full disk: said $written frames written, $n readable"
  else
    bad "full disk: the recording does not open: $(cat "$TMP/err")"
  fi
fi

echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
