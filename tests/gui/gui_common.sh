# Shared by the GUI tests: a temp dir, a private config dir (never the
# user's layout), skip rules and checks. Usage: source it with
#   WORKBENCH SHARED_DIR PNG_STATS as $1 $2 $3.
set -u
WORKBENCH=$1
SHARED=$2
PNG_STATS=$3
REAL="$SHARED/data/real/skeltrack"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
export XDG_CONFIG_HOME="$TMP/config"
export LIBGL_ALWAYS_SOFTWARE=1
# The workbench exits with Mesa's and OpenNI2's threads still alive, and
# LeakSanitizer's stop-the-world tracer then crashes now and then ("Tracer
# caught signal 11", exit 1 after a clean run). Leaks stay checked by the unit
# and CLI tests; the GUI tests keep ASan and UBSan.
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}detect_leaks=0"
failures=0

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
finish() { [ "$failures" -eq 0 ] && echo "ok" || { echo "$failures failure(s)"; exit 1; }; }

need_display() { [ -n "${DISPLAY:-}" ] || skip "no X display (./dev test runs the GUI tests under xvfb-run)"; }
need_real_frames() { [ -d "$REAL" ] || skip "needs $REAL (the real Kinect frames in ../shared); not present here"; }

# check_png FILE WIDTH HEIGHT: it exists, has that size and is not blank.
check_png() {
  local stats
  stats=$("$PNG_STATS" "$1") || { fail "$1 is not a readable PNG"; return; }
  read -r w h sd <<<"$stats"
  [ "$w" = "$2" ] && [ "$h" = "$3" ] || fail "$1 is ${w}x${h}, expected $2x$3"
  awk -v sd="$sd" 'BEGIN { exit !(sd > 10) }' || fail "$1 looks blank (pixel stddev $sd)"
}
