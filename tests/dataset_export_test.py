#!/usr/bin/env python3
"""`sleight synth export` read as another program reads it (#15 item 4).

Makes a small database with the sleight binary, exports it in each format
and loads every format with Python's standard library alone (json, tarfile,
zlib for the PNGs): the samples are all there with their named values, the
21 keypoints project through the camera matrix onto their pixels, and the
visible ones lie on the sample's mask.

    python3 tests/dataset_export_test.py --bin build/sleight
"""
import argparse
import json
import os
import struct
import subprocess
import sys
import tarfile
import tempfile
import zlib


def decode_png(data):
    """An 8-bit or 16-bit grey PNG (what the export writes) as rows of ints."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert colour == 0 and interlace == 0 and depth in (8, 16), header
    bpp = depth // 8
    stride = width * bpp
    raw = zlib.decompress(idat)
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - bpp] if i >= bpp else 0
            up = previous[i]
            up_left = previous[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - up_left
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - up_left)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else up_left)) & 255
        previous = line
        rows.append(list(line) if bpp == 1 else [line[2 * i] << 8 | line[2 * i + 1] for i in range(width)])
    return rows


def check_sample(record, mask, values_named, problems):
    """The keypoints of one sample against its camera and its mask."""
    if sorted(record["params"]) != sorted(values_named):
        problems.append(record["key"] + ": params are not the dataset's named values")
    k = record["camera"]["K"]
    height, width = len(mask), len(mask[0])
    points = record["keypoints"]
    for i, ((x, y, z), (u, v), seen) in enumerate(zip(points["camera_m"], points["image_px"], points["visibility"])):
        if z <= 0 or abs(k[0][0] * x / z + k[0][2] - u) > 0.01 or abs(k[1][1] * y / z + k[1][2] - v) > 0.01:
            problems.append("%s keypoint %d: K X / z is not its pixel" % (record["key"], i))
        if seen == 2:
            near = any(mask[min(max(int(v) + dy, 0), height - 1)][min(max(int(u) + dx, 0), width - 1)] > 0
                       for dy in range(-2, 3) for dx in range(-2, 3))
            if not near:
                problems.append("%s keypoint %d: visible but off the mask" % (record["key"], i))


def run(command):
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(command), result.stdout))
    return result.stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", required=True, help="the sleight binary")
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="sleight-dataset-")
    run([args.bin, "synth", "profile", "--out", work + "/profile"])
    run([args.bin, "synth", "--profile", work + "/profile", "--out", work + "/db", "--letters", "a,b,y",
         "--views", "3", "--per-view", "3", "--size", "96", "--chunk-size", "10"])
    samples = 27
    problems = []
    for layout in ("folder", "coco", "wds"):
        out = "%s/%s" % (work, layout)
        run([args.bin, "synth", "export", work + "/db", "--format", layout, "--out", out, "--depth"])
        with open(out + "/dataset.json") as f:
            dataset = json.load(f)
        names = dataset["values"]
        if dataset["samples"] != samples or len(names) != 52 or len(dataset["keypoint_names"]) != 21:
            problems.append(layout + ": dataset.json does not describe the database")
        parts = [p["name"] for p in dataset["parts"]]
        seen = 0
        if layout == "folder":
            for part in parts:
                for name in sorted(os.listdir("%s/%s" % (out, part))):
                    if name.endswith(".json"):
                        key = name[:-5]
                        with open("%s/%s/%s" % (out, part, name)) as f:
                            record = json.load(f)
                        with open("%s/%s/%s.mask.png" % (out, part, key), "rb") as f:
                            check_sample(record, decode_png(f.read()), names, problems)
                        with open("%s/%s/%s.depth.png" % (out, part, key), "rb") as f:
                            depth = decode_png(f.read())
                        if max(max(row) for row in depth) == 0:
                            problems.append(key + ": an empty depth image")
                        seen += 1
        elif layout == "wds":
            for part in parts:
                with tarfile.open("%s/%s.tar" % (out, part)) as tar:
                    files = {m.name: tar.extractfile(m).read() for m in tar.getmembers()}
                for name, data in files.items():
                    if name.endswith(".json"):
                        key = name[:-5]
                        check_sample(json.loads(data), decode_png(files[key + ".mask.png"]), names, problems)
                        seen += 1
        else:
            with open(out + "/annotations.json") as f:
                coco = json.load(f)
            images = {image["id"]: image for image in coco["images"]}
            for annotation in coco["annotations"]:
                image = images[annotation["image_id"]]
                with open("%s/%s" % (out, image["mask_file_name"]), "rb") as f:
                    mask = decode_png(f.read())
                flat = annotation["keypoints"]
                for i in range(21):
                    u, v, flag = flat[3 * i:3 * i + 3]
                    if flag == 2 and not any(mask[min(max(int(v) + dy, 0), 95)][min(max(int(u) + dx, 0), 95)]
                                             for dy in range(-2, 3) for dx in range(-2, 3)):
                        problems.append("coco %d keypoint %d: visible but off the mask" % (annotation["id"], i))
                if sum(1 for m in sum(mask, []) if m) != annotation["area"]:
                    problems.append("coco %d: area is not the mask's" % annotation["id"])
                seen += 1
        if seen != samples:
            problems.append("%s: %d samples, expected %d" % (layout, seen, samples))
        print("%s: %d samples read back" % (layout, seen))
    for p in problems[:20]:
        print("FAIL " + p)
    if problems:
        sys.exit("%d problems" % len(problems))
    subprocess.run(["rm", "-rf", work])
    print("every format read back with json, tarfile and zlib")


if __name__ == "__main__":
    main()
