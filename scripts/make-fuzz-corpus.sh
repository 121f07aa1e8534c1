#!/usr/bin/env bash
# Writes the seed inputs of the fuzz targets, FOLDER/fuzz_corpus/NAME/seed-*,
# from small files the sleight binary makes: a made-up profile, a database
# of 32x32 samples and one of its shards, three models, a two-letter
# sequence with its truth and labels, its track and the track's BVH. Text
# files are cut to their first frames (python3) to keep the seeds small.
# The seeds are committed: run this (after ./build.sh build) only when a
# format changes. Inputs that once crashed a target (crash-*) are not touched.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${BUILD_DIR:-build}/sleight"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
quiet() { "$@" >/dev/null 2>&1 || { echo "make-fuzz-corpus: failed: $*" >&2; exit 1; }; }

synth=(--views 1 --size 32 --chunk-size 4 --threads 2)
quiet "$bin" synth profile --out "$tmp/profile" --seed 3
quiet "$bin" synth --profile "$tmp/profile" --out "$tmp/db" --per-view 2 "${synth[@]}"
quiet "$bin" synth --profile "$tmp/profile" --out "$tmp/part" --per-view 2 "${synth[@]}" --shard 1/3
quiet "$bin" synth --profile "$tmp/profile" --out "$tmp/db3" --letters a,b,c --per-view 2 "${synth[@]}"
quiet "$bin" synth --profile "$tmp/profile" --out "$tmp/db1" --letters a --per-view 2 "${synth[@]}"
# Nearest neighbour after a global PCA; the VQPCA tree (5 nodes); no PCA;
# a grid channel of another size.
quiet "$bin" train "$tmp/db3" --out "$tmp/nearest.bin" --features silhouette --project 2
quiet "$bin" train "$tmp/db3" --out "$tmp/grid6.bin" --features silhouette+grid --grid-size 6 --project 2
quiet "$bin" train "$tmp/db" --out "$tmp/tree.bin" --features silhouette --project 3 --method tree \
  --subspace-dims 1 --search-leaves 2
quiet "$bin" train "$tmp/db1" --out "$tmp/plain.bin" --features silhouette --project 0
# The HNSW graph (model version 2); the version-1 seeds (seed-v1-*) stay as they are.
quiet "$bin" train "$tmp/db3" --out "$tmp/hnsw.bin" --features silhouette --project 2 --method hnsw --hnsw-links 4
quiet "$bin" synth sequence --word ab --profile "$tmp/profile" --out "$tmp/ab.mp4" --truth "$tmp/truth.json" \
  --labels "$tmp/labels.txt" --size 160,120 --hold 3 --transition 2 --lead 1
quiet "$bin" track "$tmp/ab.mp4" --profile "$tmp/profile" --model "$tmp/tree.bin" --out "$tmp/track.json"
quiet "$bin" export "$tmp/track.json" --profile "$tmp/profile" --bvh "$tmp/ab.bvh"

python3 - "$tmp" <<'EOF'
import json, os, struct, sys

tmp = sys.argv[1]
def load(path): return json.load(open(os.path.join(tmp, path)))
def put(folder, name, data):
    os.makedirs(folder, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(folder, name), mode) as f:
        f.write(data if isinstance(data, (bytes, str)) else json.dumps(data, indent=1) + "\n")

profile = load("profile/profile.json")
truth = load("truth.json")
track = load("track.json")

put("models/fuzz_corpus/pose", "seed-fitted.json", profile["fitted_pose"])
put("models/fuzz_corpus/pose", "seed-frame.json", truth["frames"][0]["pose"])
put("models/fuzz_corpus/pose", "seed-least.json", {"format": "sleight-pose", "version": 1})
put("models/fuzz_corpus/shape", "seed-profile.json", profile["shape"])
put("models/fuzz_corpus/shape", "seed-least.json", {"format": "sleight-shape", "version": 1})
library = json.load(open("models/poses/library.json"))
keep = [p for p in library["poses"] if p["name"] in ("t", "t-out", "g")]
put("models/fuzz_corpus/pose_library", "seed-three.json",
    {"format": "sleight-pose-library", "version": 1, "poses": keep})
put("models/fuzz_corpus/rig_mapping", "seed-readme.json",
    {"format": "sleight-rig-mapping", "version": 1, "side": "right", "metres_per_unit": 0.01,
     "joints": {"wrist": "Hand_R", "thumb-metacarpal": "Thumb1_R", "index-finger-tip": "Index4_R"}})
put("fit/fuzz_corpus/profile", "seed-synthetic.json", profile)
# A profile fitted to a photo also keeps the photo's background colours.
profile["skin"]["background"] = {"bins": "y/16,cr/8,cb/8", "hand_fraction": 0.25,
                                 "fractions": [[0, 0.5], [9000, 1.0], [16383, 0.0]]}
put("fit/fuzz_corpus/profile", "seed-background.json", profile)

put("synth/fuzz_corpus/manifest", "seed-db.json", load("db/manifest.json"))
put("synth/fuzz_corpus/shard", "seed-shard-1-of-3.json", load("part/shard-1-of-3.json"))
put("synth/fuzz_corpus/chunk", "seed-chunk-000000.bin", open(f"{tmp}/db/chunk-000000.bin", "rb").read())
put("synth/fuzz_corpus/chunk", "seed-chunk-000011.bin", open(f"{tmp}/db/chunk-000011.bin", "rb").read())
truth["frames"] = truth["frames"][:3]
put("synth/fuzz_corpus/sequence", "seed-ab.json", truth)

def classifier_part(model):
    # magic, version, header, records (kRecordValues = 37 doubles and 3 ints each), classifier,
    # the silhouette networks' count (version 3; 0 for these models), CRC.
    (n,) = struct.unpack_from("<Q", model, 12)
    at = 20 + n
    (count,) = struct.unpack_from("<Q", model, at)
    return model[at + 8 + count * (12 + 8 * 37):-8]

for name in ("nearest", "tree", "plain", "grid6", "hnsw"):
    model = open(f"{tmp}/{name}.bin", "rb").read()
    put("track/fuzz_corpus/model", f"seed-{name}.bin", model)
    put("track/fuzz_corpus/classifier", f"seed-{name}.bin", classifier_part(model))
track["frames"] = track["frames"][:3]
put("track/fuzz_corpus/track", "seed-ab.json", track)
put("track/fuzz_corpus/labels", "seed-ab.txt", open(f"{tmp}/labels.txt").read())

bvh = open(f"{tmp}/ab.bvh").read().split("\n")
motion = bvh.index("MOTION")
frames = [l for l in bvh[motion + 3:] if l]
put("anim/fuzz_corpus/bvh", "seed-ab.bvh",
    "\n".join(bvh[:motion + 1] + ["Frames: 2", bvh[motion + 2]] + frames[:2]) + "\n")
EOF
du -sh ./*/fuzz_corpus | sed 's/^/make-fuzz-corpus: /'
