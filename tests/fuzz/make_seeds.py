#!/usr/bin/env python3
"""Writes the seed corpus in tests/fuzz/corpus (run once; the files are committed).

    tests/fuzz/make_seeds.py OPENSF   # OPENSF: a built opensf binary

Seeds are small real files: a synthetic recording made by `opensf record`
(its metadata, and depth frames cropped to a few pixels), presets and --set
lines. Only the Python standard library is used (zlib for PNG)."""
import json, os, struct, subprocess, sys, tempfile, zlib

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(width, height, bit_depth, color_type, rows):
    """rows: bytes of each scanline (without the filter byte)."""
    raw = b"".join(b"\0" + r for r in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def read_gray16(path):
    """Decodes a non-interlaced 16-bit grayscale PNG into rows of ints."""
    data = open(path, "rb").read()
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR": ihdr = struct.unpack(">IIBBBBB", body)
        if kind == b"IDAT": idat += body
        pos += 12 + length
    width, height, depth, ctype, _, _, interlace = ihdr
    assert depth == 16 and ctype == 0 and interlace == 0
    raw, stride, bpp = zlib.decompress(idat), width * 2, 2
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], (prev[i - bpp] if i >= bpp else 0)
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([v for v in struct.unpack(">%dH" % width, bytes(line))])
        prev = line
    return rows


def put(target, name, content):
    os.makedirs(os.path.join(CORPUS, target), exist_ok=True)
    with open(os.path.join(CORPUS, target, name), "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode())


def main():
    opensf = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        rec = os.path.join(tmp, "rec")
        subprocess.run([opensf, "record", "--input", "synthetic:wave_right", "--out", rec, "--frames", "3",
                        "--set", "synthetic.resolution=320x240"], check=True, stdout=subprocess.DEVNULL)
        header = open(os.path.join(rec, "recording.json"), "rb").read()
        frames = open(os.path.join(rec, "frames.jsonl"), "rb").read()
        lines = frames.splitlines(keepends=True)
        two = json.loads(header)
        two["frame_count"] = 2  # two frames keep the seed under -max_len
        put("recording_metadata", "complete-with-joints", json.dumps(two, indent=2).encode() + b"\0" + b"".join(lines[:2]))
        # Interrupted: not closed, last line cut off mid-write.
        interrupted = json.loads(header)
        interrupted["complete"] = False
        interrupted.pop("frame_count", None)
        put("recording_metadata", "interrupted", json.dumps(interrupted).encode() + b"\0" + lines[0] + lines[1][:40])
        plain = json.loads(header)
        plain.pop("preset", None)
        plain["frame_count"] = 1
        no_joints = json.loads(lines[0])
        no_joints.pop("joints", None)
        no_joints.pop("mask", None)
        no_joints["color"] = "color_000000.png"
        put("recording_metadata", "colour-no-joints", json.dumps(plain).encode() + b"\0" + json.dumps(no_joints).encode() + b"\n")

        # Depth frames: a crop of a real synthetic frame, and small hand-made PNGs.
        rows = read_gray16(os.path.join(rec, "depth_000001.png"))
        crop = [r[140:172] for r in rows[90:114]]
        put("depth_png", "synthetic-crop-32x24", png(32, 24, 16, 0, [struct.pack(">32H", *r) for r in crop]))
        put("depth_png", "synthetic-320x240", open(os.path.join(rec, "depth_000002.png"), "rb").read())
        put("depth_png", "gray16-1x1", png(1, 1, 16, 0, [struct.pack(">H", 1500)]))
        put("depth_png", "gray8-4x3", png(4, 3, 8, 0, [bytes([10, 20, 30, 40])] * 3))
        put("depth_png", "rgb8-2x2", png(2, 2, 8, 2, [bytes(6)] * 2))
        put("depth_png", "gray-alpha16-2x2", png(2, 2, 16, 4, [bytes(8)] * 2))

        preset = json.loads(header)["preset"]
        put("preset", "recorded", json.dumps(preset, indent=2))
        put("preset", "tuned", json.dumps({"format": "opensf-preset", "version": 1, "params": {
            "segmentation.threshold": 0.2, "geodesic.neighbor_precision": 8, "synthetic.resolution": "320x240",
            "playback.repeat": True, "synthetic.seed": 7}}, indent=2))
        put("preset", "bare-params", '{"params": {"playback.speed": 2}}')

    put("set_option", "one", "--set\nsegmentation.threshold=0.2")
    put("set_option", "several", "--set\nsynthetic.resolution=320x240\nplayback.repeat=on\n--set\nsynthetic.seed=+12")
    put("set_option", "preset-and-set", "--preset\nmy.json\n--set\ngeodesic.neighbor_precision = 4")


if __name__ == "__main__":
    main()
