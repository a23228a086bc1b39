#!/usr/bin/env python3
"""Soak run (./dev soak; docs/robustness.md). Not part of ./dev test: it is long.

1. Tracks synthetic:demo (repeating) for FRAMES frames with `opensf track`,
   sampling its resident memory (/proc/PID/statm) against the frames done,
   and reports the slope after warm-up in KiB per 1000 frames.
2. Records a live synthetic camera (live:synthetic:demo, 30 fps) for SECONDS
   with `opensf record` and checks that no frame is lost: the recording holds
   every frame the camera produced (source indices 0..N-1, none missing),
   and the recorder reported no drop.

    tests/soak.py OPENSF [--frames 100000] [--record-seconds 600] [--out DIR]
Exit status 0 when memory is flat (slope under --max-slope) and nothing was lost."""
import argparse, json, os, re, subprocess, sys, tempfile, time

PAGE_KIB = os.sysconf("SC_PAGE_SIZE") // 1024


def rss_kib(pid):
    with open(f"/proc/{pid}/statm") as f:
        return int(f.read().split()[1]) * PAGE_KIB


def slope(points):
    """Least-squares slope of y over x."""
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx if sxx else 0.0


def sample(cmd, out_path, count_lines, period=0.5):
    """Runs cmd with stdout to out_path; returns (status, stderr, samples [(seconds, lines, rss_kib)])."""
    samples, lines, start = [], 0, time.monotonic()
    with open(out_path, "wb") as out, open(out_path, "rb") as progress, tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(cmd, stdout=out, stderr=err)
        while proc.poll() is None:
            time.sleep(period)
            if count_lines:
                lines += progress.read().count(b"\n")
            try:
                kib = rss_kib(proc.pid)
            except (FileNotFoundError, ProcessLookupError, IndexError):
                break
            if kib > 0:  # 0: the process has exited (a zombie has no pages)
                samples.append((time.monotonic() - start, lines, kib))
        proc.wait()
        err.seek(0)
        return proc.returncode, err.read().decode(errors="replace"), samples


def track_soak(opensf, frames, workdir, max_slope):
    out = os.path.join(workdir, "track.out")
    cmd = [opensf, "track", "--input", "synthetic:demo", "--frames", str(frames), "--set", "playback.repeat=true"]
    print("soak 1:", " ".join(cmd), flush=True)
    status, err, samples = sample(cmd, out, count_lines=True)
    done = sum(1 for line in open(out) if line.startswith("frame"))
    ok = status == 0 and not err.strip() and done == frames
    warmup = max(2000, frames // 10)
    steady = [(n, kib) for _, n, kib in samples if n >= warmup]
    elapsed = samples[-1][0] if samples else 0
    if len(steady) < 3:
        print(f"  too few samples after the warm-up ({warmup} frames) to measure a slope")
        return ok
    s = slope(steady) * 1000
    peak = max(kib for _, _, kib in samples)
    print(f"  {done} frames in {elapsed:.0f} s ({done / max(elapsed, 1e-9):.0f} fps), exit {status}"
          + (f", stderr: {err.strip()}" if err.strip() else ""))
    print(f"  resident memory: {steady[0][1] / 1024:.1f} MiB after the {warmup}-frame warm-up, "
          f"{steady[-1][1] / 1024:.1f} MiB at the end, peak {peak / 1024:.1f} MiB")
    print(f"  slope after warm-up: {s:+.2f} KiB per 1000 frames over {len(steady)} samples "
          f"(limit {max_slope} KiB per 1000 frames)")
    with open(os.path.join(workdir, "track-rss.csv"), "w") as f:
        f.write("seconds,frames,rss_kib\n" + "".join(f"{t:.2f},{n},{k}\n" for t, n, k in samples))
    return ok and abs(s) <= max_slope


def record_soak(opensf, seconds, workdir):
    rec = os.path.join(workdir, "rec")
    cmd = [opensf, "record", "--input", "live:synthetic:demo", "--out", rec, "--seconds", str(seconds)]
    print("soak 2:", " ".join(cmd), flush=True)
    status, err, samples = sample(cmd, os.path.join(workdir, "record.out"), count_lines=False, period=2.0)
    said = open(os.path.join(workdir, "record.out")).read().strip()
    m = re.match(r"recorded (\d+) frames", said)
    written = int(m.group(1)) if m else -1
    header = json.load(open(os.path.join(rec, "recording.json")))
    indices = [json.loads(line)["source_index"] for line in open(os.path.join(rec, "frames.jsonl"))]
    produced = indices[-1] + 1 if indices else 0
    missing = produced - len(set(indices))
    expected = int(seconds * 30)
    print(f"  opensf said: {said}" + (f"; stderr: {err.strip()}" if err.strip() else ""))
    print(f"  camera produced {produced} frames (about {expected} expected in {seconds} s at 30 fps), "
          f"recording holds {len(indices)}, missing {missing}, header frame_count {header.get('frame_count')}")
    if samples:
        kib = [k for _, _, k in samples]
        print(f"  recorder resident memory: {kib[0] / 1024:.1f} to {kib[-1] / 1024:.1f} MiB (peak {max(kib) / 1024:.1f})")
    ok = (status == 0 and "dropped" not in said and written == len(indices) == produced and missing == 0
          and header.get("complete") is True and header.get("frame_count") == written)
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("opensf")
    ap.add_argument("--frames", type=int, default=100000)
    ap.add_argument("--record-seconds", type=float, default=600)
    ap.add_argument("--max-slope", type=float, default=8.0, help="KiB per 1000 frames allowed after warm-up")
    ap.add_argument("--out", help="keep the samples and the recording here (default: a temporary folder)")
    args = ap.parse_args()
    workdir = args.out or tempfile.mkdtemp(prefix="opensf-soak-")
    os.makedirs(workdir, exist_ok=True)
    ok = True
    if args.frames > 0:
        ok &= track_soak(args.opensf, args.frames, workdir, args.max_slope)
    if args.record_seconds > 0:
        ok &= record_soak(args.opensf, args.record_seconds, workdir)
    if not args.out:
        subprocess.run(["rm", "-rf", workdir])
    print("soak:", "passed" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
