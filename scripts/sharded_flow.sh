#!/usr/bin/env bash
# The sharded database flow of a cluster (issue #17), run locally: N
# `sleight synth --shard i/N` processes at once, `sleight synth merge`, then
# `sleight train` on the merged database.
#
#   scripts/sharded_flow.sh --profile P --shards N --out DIR [--bin build/sleight]
#       [--threads T] [--check] [--train "ARGS"] [-- SYNTH_OPTIONS...]
#
# Writes DIR/parts/I (one shard each), DIR/db (the merged database),
# DIR/model.bin and DIR/logs/*.log (each step's output). SYNTH_OPTIONS go to
# every shard (and to the check): --per-view, --pitches, --seed, --chunk-size,
# ... A shard holds chunks i, i+N, ..., so N above the database's chunk count
# leaves shards empty (allowed). --threads: render threads per shard
# (default: the cores divided among the shards, at least 1). --train: more
# options for `sleight train` (e.g. "--method hnsw").
#
# --check also runs one unsharded `sleight synth` of the same options into
# DIR/single and compares the two folders file by file (the manifest and
# every chunk; not the hidden lock and state files synth keeps): the generator
# promises the same bytes (sample i depends only on the seed and i, and the
# merge writes the manifest the single run writes), so any difference fails.
#
# A rerun into the same folder with the same options resumes: each shard
# keeps its complete chunks (as `sleight synth` does), then the merge and the
# training run again. Other options in the same folder are refused by synth.
#
# Exit codes as the binary's: 2 for a bad option, 1 for a failed step; each
# failure is one line on stderr, "sharded_flow.sh: error: ...".
set -uo pipefail

me=sharded_flow.sh
fail() {  # fail CODE MESSAGE: the one error line, and the exit code.
  echo "$me: error: $2" >&2
  exit "$1"
}

bin=build/sleight
profile=""
shards=""
out=""
threads=""
check=false
train_args=""
synth_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --bin|--profile|--shards|--out|--threads|--train)
      [ $# -ge 2 ] || fail 2 "$1: needs a value"
      case "$1" in
        --bin) bin="$2" ;;
        --profile) profile="$2" ;;
        --shards) shards="$2" ;;
        --out) out="$2" ;;
        --threads) threads="$2" ;;
        --train) train_args="$2" ;;
      esac
      shift 2 ;;
    --check) check=true; shift ;;
    --) shift; synth_args=("$@"); break ;;
    -h|--help) sed -n '2,27p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) fail 2 "unknown argument '$1' (synth options go after --)" ;;
  esac
done

[ -n "$profile" ] || fail 2 "--profile: required"
[ -n "$shards" ] || fail 2 "--shards: required"
[ -n "$out" ] || fail 2 "--out: required"
[[ "$shards" =~ ^[0-9]+$ ]] && [ "$shards" -ge 1 ] && [ "$shards" -le 1024 ] ||
  fail 2 "--shards: expected a whole number from 1 to 1024, got '$shards'"
if [ -n "$threads" ]; then
  [[ "$threads" =~ ^[0-9]+$ ]] && [ "$threads" -ge 1 ] ||
    fail 2 "--threads: expected a whole number of at least 1, got '$threads'"
else
  cores=$(nproc 2>/dev/null || echo 1)
  threads=$((cores / shards))
  [ "$threads" -ge 1 ] || threads=1
fi
[ -f "$bin" ] && [ -x "$bin" ] || fail 2 "--bin: no executable sleight binary at '$bin'"
[ -f "$profile/profile.json" ] || fail 2 "--profile: no user profile (profile.json) in '$profile'"
[ ! -e "$out" ] || [ -d "$out" ] || fail 2 "--out: '$out' exists and is not a folder"
mkdir -p "$out/parts" "$out/logs" 2>/dev/null || fail 1 "$out: cannot create the folder"

# The last line a step wrote (its own error line, if it failed).
last_line() { tail -n 1 "$1" 2>/dev/null | tr -d '\r'; }
now() { date +%s.%N; }
took() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

start=$(now)
pids=()
for ((i = 0; i < shards; i++)); do
  "$bin" synth --profile "$profile" --out "$out/parts/$i" --shard "$i/$shards" --threads "$threads" \
    "${synth_args[@]}" >"$out/logs/synth-$i.log" 2>&1 &
  pids+=($!)
done
failed=""
for ((i = 0; i < shards; i++)); do
  wait "${pids[$i]}" || { [ -n "$failed" ] || failed=$i; }
done
[ -z "$failed" ] ||
  fail 1 "synth --shard $failed/$shards failed: $(last_line "$out/logs/synth-$failed.log")"
echo "synth: $shards shards in $(took "$start") s ($threads render threads each)"

step=$(now)
parts=()
for ((i = 0; i < shards; i++)); do parts+=("$out/parts/$i"); done
"$bin" synth merge "${parts[@]}" --out "$out/db" >"$out/logs/merge.log" 2>&1 ||
  fail 1 "synth merge failed: $(last_line "$out/logs/merge.log")"
samples=$(grep -o '"samples": *[0-9]*' "$out/db/manifest.json" | head -n 1 | grep -o '[0-9]*$')
echo "merge: $samples samples in $out/db ($(took "$step") s)"

step=$(now)
# shellcheck disable=SC2086  # the train options are words
"$bin" train "$out/db" --out "$out/model.bin" $train_args >"$out/logs/train.log" 2>&1 ||
  fail 1 "train failed: $(last_line "$out/logs/train.log")"
echo "train: $out/model.bin ($(took "$step") s)"

if $check; then
  step=$(now)
  "$bin" synth --profile "$profile" --out "$out/single" --threads "$(nproc 2>/dev/null || echo 1)" \
    "${synth_args[@]}" >"$out/logs/single.log" 2>&1 ||
    fail 1 "the single-process synth failed: $(last_line "$out/logs/single.log")"
  # The hidden files synth keeps beside the database (its lock, and the
  # options a resumed run must match) are no part of it.
  differ=$(diff -rq -x '.*' "$out/db" "$out/single" 2>&1 | head -n 1)
  [ -z "$differ" ] || fail 1 "the merged database differs from the single-process one: $differ"
  files=$(find "$out/db" -type f | wc -l)
  echo "check: the merged database matches the single-process one byte for byte ($files files, $(took "$step") s)"
fi
echo "done in $(took "$start") s"
