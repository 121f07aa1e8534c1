#!/usr/bin/env python3
"""The hostile run (#18): every command driven with a table of bad inputs.

    scripts/hostile_run.py [--bin build/sleight] [--work DIR] [--keep]

Starts from a finished `sleight demo` (made here, in the work folder), then
runs each case of CASES below and checks, for each:

  - the exit code is the expected one (1: a bad file or a failure, 2: a bad
    option);
  - stderr is exactly one line, and it names the file or option;
  - the case's own output folder is still empty (no new file, no temporary);
  - no file of the demo's output changed (each file's bytes hashed before
    and after);
  - the peak memory (max RSS of the process) stays under MEMORY_BOUND_MB.

Prints one line per case and a summary; exits 1 if any case fails. Python's
standard library only. Run by CTest (tests/CMakeLists.txt) and so by
.ci/run; about a minute on 2 cores.
"""
import argparse
import hashlib
import os
import shlex
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

MEMORY_BOUND_MB = 1500

# (expected exit code, text stderr must contain, command). Placeholders:
# {B} the demo's output (never changed), {X} bad inputs made below, {O} an
# empty folder for this case's outputs (must stay empty).
CASES = [
    # render, sheet
    (1, "{X}/bad.json", "render --pose {X}/bad.json --out {O}/h.png"),
    (2, "--yaw", "render --yaw nan --out {O}/h.png"),
    (1, "/proc/sleight-h.png", "render --out /proc/sleight-h.png"),
    (1, "{X}/flipped.png", "render --texture {X}/flipped.png --out {O}/h.png"),
    (1, "{X}/zero.png", "render --texture {X}/zero.png --out {O}/h.png"),
    (2, "--size", "sheet --poses {MANY_POSES} --views -40,-20,20,40 --size 1024 --out {O}/s.png"),
    (2, "--poses", "sheet --poses rest,,fist --out {O}/s.png"),
    # fit
    (1, "{X}/flipped.png", "fit {X}/flipped.png --out {O}/p"),
    (1, "{X}/empty.png", "fit {X}/empty.png --out {O}/p"),
    (1, "no hand found", "fit {X}/beige.png --out {O}/p"),
    (1, "too small", "fit {X}/tiny.png --out {O}/p"),
    (2, "--frame", "fit {B}/input.mp4 --frame 100000 --out {O}/p"),
    (2, "--frame", "fit {B}/input.mp4 --frame -1 --out {O}/p"),
    (1, "{X}/text.mp4", "fit {X}/text.mp4 --frame 0 --out {O}/p"),
    (1, "does not exist", "fit {B}/photo.png --out {O}/no/such/p"),
    (1, "/proc", "fit {B}/photo.png --out /proc/sleight-p"),
    (2, "--seed", "fit {B}/photo.png --seed -1 --out {O}/p"),
    # synth
    (1, "duplicate key 'hand'", "synth --profile {X}/dup-profile --out {O}/db"),
    (1, "mean_rgb", "synth --profile {X}/colour-profile --out {O}/db"),
    (2, "'zz'", "synth --profile {B}/profile --letters a,zz --out {O}/db"),
    (2, "--seed", "synth --profile {B}/profile --seed -1 --out {O}/db"),
    (1, "{X}/bad.json", "synth --profile {B}/profile --forms {X}/bad.json --out {O}/db"),
    (1, "{X}/nodata", "letters fit {X}/nodata --out {O}/forms.json"),
    (2, "--form", "letters fit {X}/nodata --form a~b --out {O}/forms.json"),
    (1, "duplicate key 'hand'", "enroll {X}/nodata --profile {X}/dup-profile --out {O}/p2"),
    (1, "{X}/nodata", "enroll {X}/nodata --profile {B}/profile --out {O}/p2"),
    (2, "--seed", "synth --profile {B}/profile --seed 18446744073709551616 --out {O}/db"),
    (2, "--shard", "synth --profile {B}/profile --shard 3/2 --out {O}/db"),
    (1, "does not exist", "synth --profile {B}/profile --out {O}/no/such/db"),
    (1, "no shard manifest", "synth merge {B}/db --out {O}/m"),
    (2, "--per-letter", "synth sheet {B}/db --per-letter 0 --out {O}/s.png"),
    (1, "zz", "synth sheet {X}/db-zz --out {O}/s.png"),
    (2, "--format", "synth export {B}/db --format tfrecord --out {O}/ds"),
    (2, "--rgb needs --profile", "synth export {B}/db --rgb --out {O}/ds"),
    (2, "--profile: its texture is not the one", "synth export {B}/db --rgb --profile {X}/left --out {O}/ds"),
    (1, "exists; the export writes a new folder", "synth export {B}/db --out {O}"),
    (1, "does not exist", "synth export {B}/db --out {O}/no/such/ds"),
    (1, "zz", "synth export {X}/db-zz --out {O}/ds"),
    (2, "--word", "synth sequence --word \u00e4b --out {O}/v.mp4"),
    # train, classify
    (1, "zz", "train {X}/db-zz --out {O}/m.bin"),
    (1, "views", "train {X}/db-short-views --out {O}/m.bin"),
    (2, "--hand left", "train {B}/db --hand left --out {O}/m.bin"),
    (1, "/proc", "train {B}/db --out /proc/sleight-m.bin"),
    (1, "{X}/model-flipped.bin", "classify {X}/model-flipped.bin {B}/photo.png"),
    (1, "{X}/model-cut.bin", "classify {X}/model-cut.bin {B}/photo.png"),
    (1, "too small to hold a hand", "classify {B}/model.bin {X}/tiny.png"),
    (1, "no hand found", "classify {B}/model.bin {X}/beige.png"),
    # track
    (1, "{X}/text.mp4", "track {X}/text.mp4 --profile {B}/profile --model {B}/model.bin --out {O}/t.json"),
    (1, "{X}/half.mp4", "track {X}/half.mp4 --profile {B}/profile --model {B}/model.bin --out {O}/t.json"),
    (1, "{X}/model-cut.bin", "track {B}/input.mp4 --profile {B}/profile --model {X}/model-cut.bin --out {O}/t.json"),
    (1, "is not one of the model's labels",
     "track {B}/input.mp4 --profile {B}/profile --model {B}/model.bin --labels {X}/upper.txt --out {O}/t.json"),
    (2, "--labels", "track {B}/input.mp4 --profile {B}/profile --model {B}/model.bin --labels {X}/few.txt --out {O}/t.json"),
    (2, "--hand left", "track {B}/input.mp4 --profile {B}/profile --model {B}/model.bin --hand left --out {O}/t.json"),
    (2, "--background-spread", "track {B}/input.mp4 --profile {B}/profile --model {B}/model.bin --background-spread 99 --out {O}/t.json"),
    (1, "/proc", "track {B}/input.mp4 --profile {B}/profile --model {B}/model.bin --out /proc/sleight-t.json"),
    (2, "left hand", "track {B}/input.mp4 --profile {X}/left --model {B}/model.bin --out {O}/t.json"),
    # animate, export
    (1, "'j' is not one of the track's labels", "animate {X}/track-j.json --profile {B}/profile --out {O}/a.mp4"),
    (1, "cam_from_world", "animate {X}/track-camera.json --profile {B}/profile --out {O}/a.mp4"),
    (1, "unknown key", "export {X}/track-unknown.json --profile {B}/profile --csv {O}/m.csv"),
    (1, "/dev/full", "export {B}/track.json --profile {B}/profile --csv /dev/full"),
    (1, "duplicate key 'hand'", "export {B}/track.json --profile {X}/dup-profile --bvh {O}/m.bvh"),
    (2, "--size", "animate {B}/track.json --profile {B}/profile --size 0,0 --out {O}/a.mp4"),
    (1, "{X}/text.mp4", "animate {B}/track.json --profile {B}/profile --side-by-side {X}/text.mp4 --out {O}/a.mp4"),
    (1, "the track has", "animate {B}/track.json --profile {B}/profile --side-by-side {X}/short.mp4 --out {O}/a.mp4"),
    (1, "the track has", "animate {B}/track.json --profile {B}/profile --side-by-side {X}/short.mp4 --overlay --out {O}/frames"),
    # eval, demo, the rest
    (1, "{X}/nodata", "eval letters --data {X}/nodata"),
    (2, "--protocol", "eval letters --data {X}/nodata --protocol fancy"),
    (1, "{X}/bad.json", "eval video {B}/input.mp4 --reference {X}/bad.json --out {O}/e"),
    (2, "--word", "demo --word \u00e4b --out {O}/d"),
    (2, "--bogus", "version --bogus"),
    (2, "teapot", "bench teapot"),
    (2, "unknown command", "paint"),
]


def png(width, height, rows_rgb):
    """A minimal RGB PNG (8 bits, no filter) of `rows_rgb` (bytes per row)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + row for row in rows_rgb)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)


def edit_json(src, dst, edit):
    import json
    with open(src) as f:
        value = json.load(f)
    edit(value)
    write(dst, json.dumps(value, indent=1))


def make_bad_inputs(binary, base, x):
    """The bad inputs, each made from the demo's good files, by the binary, or from scratch."""
    for args in (["synth", "profile", "--hand", "left", "--seed", "2", "--out", f"{x}/left"],
                 ["synth", "sequence", "--word", "a", "--profile", f"{base}/profile", "--out", f"{x}/short.mp4"]):
        code, err, _ = run(binary, args)
        if code != 0:
            sys.exit(f"hostile_run: sleight {' '.join(args)} failed ({code}): {err.strip()}")
    write(f"{x}/bad.json", "{\n \"format\": \"sleight-pose\",\n ]")
    skin = bytes([224, 172, 140])
    good = png(32, 32, [skin * 32] * 32)
    flipped = bytearray(good)
    flipped[good.find(b"IDAT") + 8] ^= 0x5A
    write(f"{x}/flipped.png", bytes(flipped))
    write(f"{x}/zero.png", good[:16] + b"\0" * 8 + good[24:])
    write(f"{x}/empty.png", b"")
    write(f"{x}/beige.png", png(320, 240, [skin * 320] * 240))
    write(f"{x}/tiny.png", png(3, 3, [skin * 3] * 3))
    write(f"{x}/text.mp4", "this is not a video\n")
    with open(f"{base}/input.mp4", "rb") as f:
        video = f.read()
    write(f"{x}/half.mp4", video[: len(video) // 2])
    shutil.copytree(f"{base}/profile", f"{x}/dup-profile")
    with open(f"{base}/profile/profile.json") as f:
        profile = f.read()
    write(f"{x}/dup-profile/profile.json", profile.replace('"hand":', '"hand": "right",\n  "hand":', 1))
    shutil.copytree(f"{base}/profile", f"{x}/colour-profile")
    edit_json(f"{base}/profile/profile.json", f"{x}/colour-profile/profile.json",
              lambda p: p["skin"].__setitem__("mean_rgb", [-1000, 100, 100]))
    shutil.copytree(f"{base}/db", f"{x}/db-zz")
    edit_json(f"{base}/db/manifest.json", f"{x}/db-zz/manifest.json", lambda m: m["labels"].__setitem__(0, "zz"))
    shutil.copytree(f"{base}/db", f"{x}/db-short-views")
    edit_json(f"{base}/db/manifest.json", f"{x}/db-short-views/manifest.json",
              lambda m: m.__setitem__("views", m["views"][:1]))
    with open(f"{base}/model.bin", "rb") as f:
        model = bytearray(f.read())
    write(f"{x}/model-cut.bin", bytes(model[:100]))
    model[len(model) // 2] ^= 0x01
    write(f"{x}/model-flipped.bin", bytes(model))
    with open(f"{base}/input-labels.txt") as f:
        labels = f.read().splitlines()
    write(f"{x}/upper.txt", "\n".join(label.upper() if label != "-" else label for label in labels) + "\n")
    write(f"{x}/few.txt", "\n".join(labels[:3]) + "\n")
    edit_json(f"{base}/track.json", f"{x}/track-j.json", lambda t: t["frames"][3].__setitem__("letter", "j"))
    edit_json(f"{base}/track.json", f"{x}/track-camera.json",
              lambda t: t["camera"]["cam_from_world"][0].__setitem__(3, 0.1))  # the camera moved
    edit_json(f"{base}/track.json", f"{x}/track-unknown.json", lambda t: t.__setitem__("colour", "red"))
    os.makedirs(f"{x}/nodata", exist_ok=True)


def digest(folder):
    """Every file under `folder`, path -> SHA-256 of its bytes."""
    files = {}
    for root, _, names in os.walk(folder):
        for name in names:
            path = os.path.join(root, name)
            with open(path, "rb") as f:
                files[os.path.relpath(path, folder)] = hashlib.sha256(f.read()).hexdigest()
    return files


def run(binary, args):
    """Runs the binary; returns (exit code, stderr text, peak RSS in MB)."""
    process = subprocess.Popen([binary] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               stdin=subprocess.DEVNULL)
    stderr = process.stderr.read()
    _, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    return process.returncode, stderr.decode("utf-8", "replace"), usage.ru_maxrss / 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", default=os.path.join(os.path.dirname(__file__), "..", "build", "sleight"))
    parser.add_argument("--work", help="work folder (default: a temporary one, removed at the end)")
    parser.add_argument("--keep", action="store_true", help="keep the work folder")
    options = parser.parse_args()
    binary = os.path.abspath(options.bin)
    if not os.access(binary, os.X_OK):
        sys.exit(f"hostile_run: {binary}: no such program (build it: ./build.sh build)")
    work = options.work or tempfile.mkdtemp(prefix="sleight-hostile-")
    base, x = f"{work}/base", f"{work}/bad"
    start = time.time()
    if not os.path.exists(f"{base}/report.html"):
        code, err, _ = run(binary, ["demo", "--word", "ab", "--out", base])
        if code != 0:
            sys.exit(f"hostile_run: the demo failed ({code}): {err.strip()}")
    shutil.rmtree(x, ignore_errors=True)
    make_bad_inputs(binary, base, x)
    before = digest(base)
    failures, peak = 0, 0.0
    many_poses = ",".join(["rest"] * 100)
    for number, (expected, mention, command) in enumerate(CASES, 1):
        out = f"{work}/out/{number:02d}"
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(out)
        fill = dict(B=base, X=x, O=out, MANY_POSES=many_poses)
        args = [part.format(**fill) for part in shlex.split(command)]
        code, err, rss = run(binary, args)
        peak = max(peak, rss)
        lines = err.splitlines()
        problems = []
        if code != expected:
            problems.append(f"exit {code}, expected {expected}")
        if len(lines) != 1:
            problems.append(f"{len(lines)} lines on stderr")
        if mention.format(**fill) not in err:
            problems.append(f"stderr does not name {mention.format(**fill)!r}")
        left = sorted(os.listdir(out))
        if left:
            problems.append(f"left {', '.join(left)}")
        if rss > MEMORY_BOUND_MB:
            problems.append(f"{rss:.0f} MB, over {MEMORY_BOUND_MB}")
        after = digest(base)
        if after != before:
            changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
            problems.append(f"changed {', '.join(changed)}")
            before = after
        failures += bool(problems)
        shown = " ".join(shlex.quote(a.replace(work, "W")) for a in args)
        status = "ok  " if not problems else "FAIL"
        print(f"{status} {number:2d} exit {code} {rss:5.0f} MB  sleight {shown}", flush=True)
        for p in problems:
            print(f"       {p}", flush=True)
        if problems or len(lines) != 1:
            for line in lines[:5]:
                print(f"       stderr: {line}", flush=True)
    print(f"hostile_run: {len(CASES) - failures} of {len(CASES)} cases held (exit code, one line naming the "
          f"file or option, no file left or changed, at most {MEMORY_BOUND_MB} MB; peak {peak:.0f} MB), "
          f"{time.time() - start:.0f} s", flush=True)
    if not options.keep and not options.work:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
