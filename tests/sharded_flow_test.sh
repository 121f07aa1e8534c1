#!/usr/bin/env bash
# CTest's tests/sharded_flow_test: scripts/sharded_flow.sh with 3 shards on a
# made-up profile and a small database (24 letters x 15 views x 2, chunks of
# 128 samples: 6 chunks, 2 a shard). The merged database must equal a
# single-process synth of the same options file for file (checked here as
# well as by the script's --check), the model must train on it and read
# rendered letters (c and y from the front), and bad input (no shards, a
# missing binary or profile) must give one error line and a non-zero exit.
#
#   sharded_flow_test.sh SLEIGHT_BINARY SCRIPT
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: sharded_flow_test.sh SLEIGHT_BINARY SCRIPT" >&2; exit 2; }
bin=$1 script=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/sleight-sharded.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

fail() { echo "sharded_flow_test: FAILED: $*" >&2; exit 1; }
step() { echo "sharded_flow_test: [$SECONDS s] $*"; }

step "a made-up profile"
"$bin" synth profile --seed 5 --out "$tmp/prof" >/dev/null
synth_options=(--per-view 2 --seed 3 --chunk-size 128)

step "the flow, 3 shards, with the check"
bash "$script" --bin "$bin" --profile "$tmp/prof" --shards 3 --out "$tmp/flow" --check -- "${synth_options[@]}" \
  >"$tmp/flow.log" 2>&1 || { cat "$tmp/flow.log"; fail "the flow failed"; }
cat "$tmp/flow.log"
grep -q "merge: 720 samples" "$tmp/flow.log" || fail "the merged database does not hold 720 samples"
grep -q "matches the single-process one byte for byte" "$tmp/flow.log" || fail "no check line"
for i in 0 1 2; do
  [ -f "$tmp/flow/parts/$i/shard-$i-of-3.json" ] || fail "shard $i wrote no shard manifest"
  [ "$(find "$tmp/flow/parts/$i" -name 'chunk-*.bin' | wc -l)" -eq 2 ] || fail "shard $i does not hold 2 chunks"
done
# Not only the script's word for it.
diff -r -x '.*' "$tmp/flow/db" "$tmp/flow/single" >/dev/null || fail "the merged and single-process databases differ"
[ "$(find "$tmp/flow/db" -name 'chunk-*.bin' | wc -l)" -eq 6 ] || fail "the merged database does not hold 6 chunks"

step "the model reads rendered letters"
for letter in c y; do
  "$bin" render --profile "$tmp/prof" --pose $letter --size 256 --distance 0.8 --background 0.25,0.35,0.6 \
    --out "$tmp/$letter.png" >/dev/null 2>&1 || fail "render $letter"
  "$bin" classify "$tmp/flow/model.bin" "$tmp/$letter.png" --json >"$tmp/classify.log" 2>&1 ||
    { cat "$tmp/classify.log"; fail "classify $letter"; }
  grep -q "\"letter\": *\"$letter\"" "$tmp/classify.log" ||
    { cat "$tmp/classify.log"; fail "a rendered $letter was not read as $letter"; }
done

step "bad input: one error line, a non-zero exit, no folder"
expect_one_error() {  # CODE NEEDLE ARGS...: the script with ARGS
  local code=$1 needle=$2
  shift 2
  local got=0
  bash "$script" "$@" >"$tmp/out.log" 2>"$tmp/err.log" || got=$?
  [ "$got" -eq "$code" ] || fail "'$*' exited $got, expected $code: $(cat "$tmp/err.log")"
  [ "$(wc -l <"$tmp/err.log")" -eq 1 ] || fail "'$*' wrote not one line on stderr: $(cat "$tmp/err.log")"
  grep -q -- "sharded_flow.sh: error: .*$needle" "$tmp/err.log" || fail "'$*' did not say '$needle': $(cat "$tmp/err.log")"
  # A bad option is refused before anything is made.
  [ "$code" -ne 2 ] || [ ! -e "$tmp/bad" ] || fail "'$*' made $tmp/bad"
}
ok=(--bin "$bin" --profile "$tmp/prof" --out "$tmp/bad")
expect_one_error 2 "--shards" "${ok[@]}" --shards 0
expect_one_error 2 "--shards" "${ok[@]}" --shards three
expect_one_error 2 "--shards: required" "${ok[@]}"
expect_one_error 2 "--bin" --bin "$tmp/no-such-sleight" --profile "$tmp/prof" --shards 3 --out "$tmp/bad"
expect_one_error 2 "--profile" --bin "$bin" --profile "$tmp/no-such-profile" --shards 3 --out "$tmp/bad"
expect_one_error 2 "--out" --bin "$bin" --profile "$tmp/prof" --shards 3 --out "$tmp/flow.log"
# A bad synth option fails in the shards: the shard's own error line.
expect_one_error 1 "--per-view" "${ok[@]}" --shards 3 -- --per-view -1
[ ! -e "$tmp/bad/db" ] || fail "a failed flow left a merged database"
step "passed"
