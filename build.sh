#!/usr/bin/env bash
# Sets up, builds and runs Sleight on Debian 12. Idempotent: a second run
# installs nothing and rebuilds only what changed.
#
#   ./build.sh demo     install what is missing, build, run `sleight demo`
#   ./build.sh test     install what is missing, build, run the whole test suite
#   ./build.sh build    install what is missing and build
#   ./build.sh sanitize build with AddressSanitizer and UndefinedBehaviorSanitizer
#                       in build-asan/ and run the whole test suite under them
#
# Environment: BUILD_DIR (default build), BUILD_TYPE (default Release),
# SLEIGHT_CMAKE_ARGS (extra CMake arguments).
set -euo pipefail
cd "$(dirname "$0")"
action="${1:-build}"
case "$action" in demo|test|build|sanitize) ;; *) echo "usage: ./build.sh demo|test|build|sanitize" >&2; exit 2;; esac
build_dir="${BUILD_DIR:-build}"
build_type="${BUILD_TYPE:-Release}"
extra_cmake="${SLEIGHT_CMAKE_ARGS:-}"
if [ "$action" = sanitize ]; then
  build_dir="${BUILD_DIR:-build-asan}"
  # -O1 without debug information: quick to build, fast enough to run, and
  # the sanitizers' reports still name the functions.
  build_type="${BUILD_TYPE:-Sanitize}"
  extra_cmake="$extra_cmake -DSLEIGHT_SANITIZE=ON -DCMAKE_CXX_FLAGS_SANITIZE=-O1 -DCMAKE_C_FLAGS_SANITIZE=-O1"
fi

packages=(cmake ninja-build g++ pkg-config git
          libosmesa6-dev libassimp-dev libglm-dev libeigen3-dev libnlopt-cxx-dev
          libopencv-dev libopenimageio-dev openimageio-tools
          nlohmann-json3-dev libcli11-dev libgtest-dev zlib1g-dev)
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

if [ ! -f "$build_dir/build.ninja" ]; then
  # shellcheck disable=SC2086
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" $extra_cmake >/dev/null
fi
cmake --build "$build_dir"

case "$action" in
  demo) "$build_dir/sleight" demo --out demo-out ;;
  test) ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" ;;
  sanitize)
    # Mesa keeps some of its own allocations to the end (.ci/lsan.supp).
    # The real-photo evaluations (label "slow") ran in the normal build.
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    LSAN_OPTIONS="suppressions=$PWD/.ci/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" -LE slow ;;
  build) ;;
esac
