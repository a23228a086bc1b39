#!/usr/bin/env bash
# The opensf CLI end to end: exit status 0 on success, non-zero with exactly
# one line on stderr on any error. Usage: cli_test.sh OPENSF SHARED_DIR
set -u
OPENSF=$1
SHARED=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
failures=0 passed=0

ok() { passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_ok DESCRIPTION CMD...
expect_ok() {
  local what=$1; shift
  if "$@" >"$TMP/out" 2>"$TMP/err"; then ok; else bad "$what: exit $? ($(cat "$TMP/err"))"; fi
}
# expect_error DESCRIPTION TEXT CMD...: non-zero exit, one stderr line containing TEXT
expect_error() {
  local what=$1 text=$2; shift 2
  if "$@" >"$TMP/out" 2>"$TMP/err"; then bad "$what: succeeded"; return; fi
  local lines
  lines=$(grep -vc '^libpng' "$TMP/err")
  if [ "$lines" -ne 1 ]; then bad "$what: $lines lines on stderr: $(cat "$TMP/err")"; return; fi
  if ! grep -q -- "$text" "$TMP/err"; then bad "$what: stderr lacks '$text': $(cat "$TMP/err")"; return; fi
  ok
}

expect_ok "params text" "$OPENSF" params
grep -q "segmentation.threshold" "$TMP/out" || bad "params text lacks segmentation.threshold"
expect_ok "params json" "$OPENSF" params --format json
python3 -c "import json,sys; d=json.load(open('$TMP/out')); assert any(p['key']=='geodesic.max_z_dist' for p in d)" \
  || bad "params json is not the registry"
expect_ok "params md" "$OPENSF" params --format md

expect_error "no subcommand" "subcommand" "$OPENSF"
expect_error "unknown source" "does not exist" "$OPENSF" info /no/such/thing
expect_error "bad --set key" "unknown parameter 'nope.x'" "$OPENSF" track --input /no/such --set nope.x=1
expect_error "bad --set range" "segmentation.threshold" "$OPENSF" track --set segmentation.threshold=99
expect_error "bad --set syntax" "key=value" "$OPENSF" track --set segmentation.threshold
echo '{"params": {"tracking.lifespan": "x"}}' > "$TMP/bad.json"
expect_error "bad preset" "tracking.lifespan" "$OPENSF" track --preset "$TMP/bad.json"
expect_error "missing preset" "does not exist" "$OPENSF" track --preset "$TMP/none.json"

# A folder of PNGs converts to a recording with the same frames.
mkdir -p "$TMP/eight"
printf '\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x10\0\0\0\x10\x08\0\0\0\0' > "$TMP/eight/a.png"
expect_error "8-bit frame" "8-bit" "$OPENSF" info "$TMP/eight"
if [ -d "$SHARED/data/real/skeltrack" ]; then
  expect_ok "convert real frames" "$OPENSF" convert "$SHARED/data/real/skeltrack" --out "$TMP/rec"
  expect_ok "info on the conversion" "$OPENSF" info "$TMP/rec" --format json
  python3 -c "import json; d=json.load(open('$TMP/out')); assert d['frame_count']==6 and d['width']==640, d" \
    || bad "converted recording is not 6 frames of 640x480"
  expect_error "convert onto a recording" "not empty" "$OPENSF" convert "$SHARED/data/real/skeltrack" --out "$TMP/rec"
  expect_ok "track real frames" "$OPENSF" track --input "$TMP/rec" --frames 3
  [ "$(grep -c '^frame' "$TMP/out")" -eq 3 ] || bad "track --frames 3 printed $(grep -c '^frame' "$TMP/out") frames"
  expect_ok "record a recording" "$OPENSF" record --input "$TMP/rec" --out "$TMP/rec2" --frames 4
  grep -q "recorded 4 frames" "$TMP/out" || bad "record --frames 4 said: $(cat "$TMP/out")"
  expect_error ".oni from a folder" "OpenNI2 device" "$OPENSF" record --input "$TMP/rec" --out "$TMP/x.oni"
else
  echo "skipped the real-frame checks: $SHARED/data/real/skeltrack is not here"
fi

expect_ok "record the Dummy device" "$OPENSF" record --input openni:Dummy --out "$TMP/dummy" --frames 5
expect_ok "info on it" "$OPENSF" info "$TMP/dummy" --format json
python3 -c "import json; d=json.load(open('$TMP/out')); assert d['frame_count']==5 and d['width']==320, d" \
  || bad "Dummy recording is not 5 frames of 320x240"
expect_error "no such OpenNI2 device" "cannot be opened" "$OPENSF" info openni:NoSuchDevice
expect_error "bad Kinect index" "must be a number" "$OPENSF" info freenect:one

# opensf bench: every stage in the text and in the JSON, warm-up said.
expect_ok "bench text" "$OPENSF" bench --input synthetic:still --frames 5 --warmup 2
for stage in input segmentation geodesic features tracking fitting pipeline total; do
  grep -q "^$stage " "$TMP/out" || bad "bench text lacks the stage '$stage': $(cat "$TMP/out")"
done
grep -q "warm-up, excluded" "$TMP/out" || bad "bench text does not say the warm-up is excluded"
grep -q "peak resident memory" "$TMP/out" || bad "bench text lacks the peak resident memory"
grep -q "heap allocations per frame" "$TMP/out" || bad "bench text lacks the allocations"
expect_ok "bench json" "$OPENSF" bench --input synthetic:still --frames 5 --warmup 2 --format json
python3 - "$TMP/out" <<'PY' || bad "bench json is incomplete: $(cat "$TMP/out")"
import json, sys
d = json.load(open(sys.argv[1]))
stages = d["stages_ms"]
for s in ("input", "segmentation", "geodesic", "features", "tracking", "fitting", "pipeline", "total"):
    for k in ("median", "p95", "max"):
        assert stages[s][k] >= 0, (s, k)
    assert stages[s]["median"] <= stages[s]["p95"] <= stages[s]["max"], s
assert d["frames_measured"] == 5 and d["warmup_frames_excluded"] == 2, d
assert d["peak_resident_mib"] > 0 and d["fps"]["pipeline"] > 0
a = d["pipeline_allocations_per_frame"]
assert (isinstance(a, dict) and a["median"] >= 0) == d["allocation_counting"], a
PY
expect_ok "eval --features json" "$OPENSF" eval --input synthetic:still --frames 130 --features --format json
python3 -c "
import json; d=json.load(open('$TMP/out')); names=[e['extremity'] for e in d['extremities']]
assert names==['head_top','left_hand_tip','right_hand_tip','left_toe','right_toe'], names
assert d['overall']['visible_frames']>0 and 0<=d['overall']['within_10cm']<=1" || bad "eval --features json: $(head -c 300 "$TMP/out")"
expect_error "bench --frames 0" "--frames" "$OPENSF" bench --input synthetic:still --frames 0
expect_error "bench on a missing source" "does not exist" "$OPENSF" bench --input "$TMP/none"
if [ -d "$SHARED/data/real/skeltrack" ]; then
  # A 6-frame folder is played again until 20 frames are measured.
  expect_ok "bench on the real frames" "$OPENSF" bench --input "$SHARED/data/real/skeltrack" --empty-background --frames 20 --warmup 6 --format json
  python3 -c "import json; d=json.load(open('$TMP/out')); assert d['frames_measured']==20 and d['recording_rewinds']>=3 and d['frames_with_user']==20, d" \
    || bad "bench on the real frames: $(cat "$TMP/out")"
fi

echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
