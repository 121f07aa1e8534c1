#!/usr/bin/env bash
# Sets up, builds and runs Sleight on Debian 12. Idempotent: a second run
# installs nothing and rebuilds only what changed.
#
#   ./build.sh demo     install what is missing, build the sleight binary only,
#                       run `sleight demo`
#   ./build.sh test     install what is missing, build everything, run the whole
#                       test suite (unit, end-to-end, fuzz corpora, real photos)
#   ./build.sh build    install what is missing and build everything
#   ./build.sh sanitize build the libraries, their unit tests and the fuzz
#                       targets with clang, AddressSanitizer and
#                       UndefinedBehaviorSanitizer in build-asan/, and run those
#                       tests and every fuzz corpus under them (the binary and
#                       the end-to-end tests run in the normal build only)
#   ./build.sh fuzz     the same build; run every fuzz target for FUZZ_SECONDS
#                       from a copy of its corpus, FUZZ_JOBS at a time
#
# Environment: BUILD_DIR (default build), BUILD_TYPE (default Release),
# SLEIGHT_CMAKE_ARGS (extra CMake arguments), FUZZ_SECONDS (default 60 per
# target; .ci/run uses 8), FUZZ_JOBS (default: the number of cores).
set -euo pipefail
cd "$(dirname "$0")"
action="${1:-build}"
case "$action" in demo|test|build|sanitize|fuzz) ;; *) echo "usage: ./build.sh demo|test|build|sanitize|fuzz" >&2; exit 2;; esac
build_dir="${BUILD_DIR:-build}"
build_type="${BUILD_TYPE:-Release}"
extra_cmake="${SLEIGHT_CMAKE_ARGS:-}"
sanitized=false
if [ "$action" = sanitize ] || [ "$action" = fuzz ]; then
  sanitized=true
  build_dir="${BUILD_DIR:-build-asan}"
  # clang, for libFuzzer: one build gives the sanitized suite and the fuzzers.
  export CC=clang CXX=clang++
  # -O1 without debug information: quick to build, fast enough to run, and
  # the sanitizers' reports still name the functions.
  build_type="${BUILD_TYPE:-Sanitize}"
  extra_cmake="$extra_cmake -DSLEIGHT_FUZZ=ON -DSLEIGHT_BUILD_CLI=OFF -DCMAKE_CXX_FLAGS_SANITIZE=-O1 -DCMAKE_C_FLAGS_SANITIZE=-O1"
fi

packages=(cmake ninja-build g++ pkg-config git
          libosmesa6-dev libassimp-dev libglm-dev libeigen3-dev libnlopt-cxx-dev
          libopencv-dev opencv-data libopenimageio-dev openimageio-tools
          nlohmann-json3-dev libcli11-dev libgtest-dev zlib1g-dev libpng-dev python3
          pybind11-dev python3-dev python3-numpy python3-pytest libhnswlib-dev
          clang-format libtorch-dev)
# clang's sanitizer and libFuzzer runtimes, and llvm-symbolizer for their reports.
$sanitized && packages+=(clang libclang-rt-14-dev llvm)
# With SLEIGHT_TIMES=FILE, each phase appends "ACTION PHASE SECONDS" to FILE
# (.ci/run prints them as a table).
phase_start=$SECONDS
phase_done() {
  local took=$((SECONDS - phase_start))
  echo "build.sh: $action: $1 took $took s" >&2
  [ -z "${SLEIGHT_TIMES:-}" ] || echo "$action $1 $took" >>"$SLEIGHT_TIMES"
  phase_start=$SECONDS
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
command -v npm >/dev/null || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "build.sh: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

scripts/fetch-rig.sh
phase_done install

if $sanitized && [ -f "$build_dir/CMakeCache.txt" ] && ! grep -q '^SLEIGHT_FUZZ:BOOL=ON' "$build_dir/CMakeCache.txt"; then
  echo "build.sh: $build_dir/ was configured without clang and SLEIGHT_FUZZ; remove it and run again" >&2
  exit 1
fi
if [ ! -f "$build_dir/build.ninja" ]; then
  # shellcheck disable=SC2086
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" $extra_cmake >/dev/null
elif $sanitized && ! grep -q '^SLEIGHT_BUILD_CLI:BOOL=OFF' "$build_dir/CMakeCache.txt"; then
  # A build-asan/ from before the sanitized build left out the binary.
  cmake "$build_dir" -DSLEIGHT_BUILD_CLI=OFF >/dev/null
fi
# The demo needs the binary alone: no test or fuzz target is built for it.
if [ "$action" = demo ]; then
  cmake --build "$build_dir" --target sleight
else
  cmake --build "$build_dir"
fi
phase_done build

# One fuzz target for FUZZ_SECONDS on a copy of its corpus (new inputs stay
# in the copy); writes NAME.log and NAME.result (one line) in $2.
fuzz_one() {
  local name="$1" out="$2" binary="$3" corpus="$4" dict="$5" seconds="$6"
  local tag="${name//\//_}" status=0
  mkdir -p "$out/$tag.corpus"
  cp -r "$corpus/." "$out/$tag.corpus/"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  LSAN_OPTIONS="suppressions=$PWD/.ci/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$binary" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    ${dict:+-dict="$dict"} -artifact_prefix="$out/$tag-" "$out/$tag.corpus" >"$out/$tag.log" 2>&1 || status=$?
  local runs cov corp result=ok
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$tag.log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$out/$tag.log" | tail -1 | cut -d' ' -f2 || true)
  corp=$(grep -o 'corp: [0-9]*' "$out/$tag.log" | tail -1 | cut -d' ' -f2 || true)
  [ "$status" -eq 0 ] || result="FAILED (exit $status; see $out/$tag.log)"
  printf '%-22s %10s runs  cov %6s  corpus %5s  %s\n' "$name" "${runs:-?}" "${cov:-?}" "${corp:-?}" "$result" \
    >"$out/$tag.result"
}

run_fuzzers() {
  local seconds="${FUZZ_SECONDS:-60}" jobs="${FUZZ_JOBS:-$(nproc)}" out="$build_dir/fuzz-out" running=0
  rm -rf "$out"
  mkdir -p "$out"
  echo "build.sh: fuzzing each target for $seconds s, $jobs at a time (logs in $out)" >&2
  while IFS=$'\t' read -r name binary corpus dict; do
    fuzz_one "$name" "$out" "$binary" "$corpus" "$dict" "$seconds" </dev/null &
    running=$((running + 1))
    if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
  done <"$build_dir/fuzzers.txt"
  wait
  cat "$out"/*.result
  ! grep -q FAILED "$out"/*.result
}

case "$action" in
  demo) "$build_dir/sleight" demo --out demo-out ;;
  test) ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" ;;
  sanitize)
    # Mesa keeps some of its own allocations to the end (.ci/lsan.supp).
    # This build holds the libraries' unit tests and the fuzz corpora only.
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    LSAN_OPTIONS="suppressions=$PWD/.ci/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" ;;
  fuzz) run_fuzzers ;;
  build) ;;
esac
[ "$action" = build ] || phase_done run
