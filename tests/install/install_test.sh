#!/usr/bin/env bash
# CTest's tests/install: `cmake --install` into a temporary prefix, then a
# program outside the project (consumer/) built against that prefix twice,
# with find_package(Sleight) and with pkg-config, run from the prefix's bin/
# with SLEIGHT_ASSETS unset: it loads the default rig from the installed
# share/sleight, renders a pose to a mask and reads a database the installed
# binary made. Then the installed binary without its assets, with a
# SLEIGHT_ASSETS naming an empty folder and one naming no folder: one error
# line each, exit 1. It never skips: everything it uses is installed by
# ./build.sh. INSTALLED_ASSETS is the data folder of the prefix the build
# was configured with (PREFIX/share/sleight), the lookup's last resort.
#
#   install_test.sh BUILD_DIR LIBDIR CMAKE CXX GENERATOR MAKE_PROGRAM INSTALLED_ASSETS
set -euo pipefail
usage="usage: install_test.sh BUILD_DIR LIBDIR CMAKE CXX GENERATOR MAKE_PROGRAM INSTALLED_ASSETS"
[ $# -eq 7 ] || { echo "$usage" >&2; exit 2; }
build=$1 libdir=$2 cmake=$3 cxx=$4 generator=$5 make_program=$6 installed_assets=$7
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/sleight-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$(cd "$tmp" && pwd -P)/prefix  # canonical: the loader reports canonical paths
assets=$prefix/share/sleight
# The lookup is under test: nothing may point it at the source tree.
unset SLEIGHT_ASSETS

fail() { echo "install_test: FAILED: $*" >&2; exit 1; }
step() { echo "install_test: [$SECONDS s] $*"; }
expect_file() { [ -f "$prefix/$1" ] || fail "$prefix/$1 was not installed"; }

step "cmake --install $build --prefix $prefix"
"$cmake" --install "$build" --prefix "$prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
for f in bin/sleight "$libdir"/libsleight_util.a "$libdir"/libsleight_anim.a "$libdir"/libsleight_eval.a \
         include/sleight/util/error.h include/sleight/render/renderer.h include/sleight/anim/export.h \
         include/sleight/eval/letter_eval.h include/sleight/eval/photo_index.h \
         share/sleight/rig/left.glb share/sleight/rig/right.glb share/sleight/LICENSE \
         share/sleight/LICENSE-webxr-generic-hand.txt \
         "$libdir"/cmake/Sleight/SleightConfig.cmake "$libdir"/cmake/Sleight/SleightConfigVersion.cmake \
         "$libdir"/cmake/Sleight/SleightTargets.cmake "$libdir"/pkgconfig/sleight.pc; do
  expect_file "$f"
done
left_out=$(find "$prefix" -name '*_test*' -o -name '*_fuzz*' -o -name 'test_support.h' -o -name '*bench*' \
           -o -name 'libsleight_test_main.a')
[ -z "$left_out" ] || fail "installed what is not the product's: $left_out"

step "a small database with the installed binary"
"$prefix/bin/sleight" synth profile --out "$tmp/profile" >"$tmp/synth.log" 2>&1 &&
"$prefix/bin/sleight" synth --profile "$tmp/profile" --out "$tmp/db" --letters a,b --views 2 --per-view 1 \
  --size 48 >>"$tmp/synth.log" 2>&1 || { cat "$tmp/synth.log"; fail "sleight synth"; }

# The silhouette networks' libtorch module, when built, is installed in
# lib/sleight and found from the prefix's bin/ (not from the build tree).
if [ -f "$build/lib/sleight/libsleight_nets.so" ]; then
  step "a silhouette network with the installed binary and module"
  expect_file "$libdir/sleight/libsleight_nets.so"
  LD_DEBUG=files "$prefix/bin/sleight" train "$tmp/db" --networks 1 --net-epochs 1 --out "$tmp/nets.bin" \
    >"$tmp/train.log" 2>&1 || { tail -5 "$tmp/train.log"; fail "sleight train --networks 1"; }
  grep -q "file=$prefix/$libdir/sleight/libsleight_nets.so" "$tmp/train.log" ||
    fail "sleight train did not load $prefix/$libdir/sleight/libsleight_nets.so: $(grep -o 'file=[^ ]*nets[^ ]*' "$tmp/train.log" | head -1)"
fi

# The consumer's output when run from the prefix's bin/: the installed
# assets, a rendered hand, the database's 2 letters x 2 views x 1 samples.
check_consumer() {
  local name=$1 out
  cp "$2" "$prefix/bin/$name"
  out=$(cd "$tmp" && "$prefix/bin/$name" "$tmp/db") || fail "$name: $out"
  echo "$out" | sed "s/^/  $name: /"
  grep -qx "assets: $assets" <<<"$out" || fail "$name did not find the assets in $assets"
  local pixels
  pixels=$(sed -n 's/^hand pixels: //p' <<<"$out")
  [ "${pixels:-0}" -gt 500 ] || fail "$name rendered ${pixels:-no} hand pixels"
  grep -qx "samples: 4" <<<"$out" || fail "$name did not read the database's 4 samples"
}

step "consumer with find_package(Sleight), CMAKE_PREFIX_PATH=$prefix"
"$cmake" -S "$here/consumer" -B "$tmp/with-cmake" -G "$generator" -DCMAKE_MAKE_PROGRAM="$make_program" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE= -DCMAKE_CXX_FLAGS=-O0 -DCMAKE_PREFIX_PATH="$prefix" \
  >"$tmp/configure.log" || { cat "$tmp/configure.log"; fail "configuring the consumer"; }
grep -qx "Sleight_DIR:PATH=$prefix/$libdir/cmake/Sleight" "$tmp/with-cmake/CMakeCache.txt" ||
  fail "find_package(Sleight) did not take $prefix: $(grep Sleight_DIR "$tmp/with-cmake/CMakeCache.txt")"
"$cmake" --build "$tmp/with-cmake" >"$tmp/build.log" || { cat "$tmp/build.log"; fail "building the consumer"; }
check_consumer consumer-cmake "$tmp/with-cmake/consumer"

step "consumer with pkg-config, PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig"
command -v pkg-config >/dev/null || fail "pkg-config is not installed"
pc() { PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig" pkg-config "$@" sleight || fail "pkg-config $* sleight"; }
cflags=$(pc --cflags) libs=$(pc --libs) static_libs=$(pc --libs --static)
# One compile; linked with and without --static (both work: see sleight.pc).
# shellcheck disable=SC2086
"$cxx" -std=c++20 -O0 $cflags -c "$here/consumer/main.cc" -o "$tmp/main.o" || fail "compiling with pkg-config"
# shellcheck disable=SC2086
"$cxx" "$tmp/main.o" -o "$tmp/consumer-pc" $libs || fail "linking with pkg-config --libs"
# shellcheck disable=SC2086
"$cxx" "$tmp/main.o" -o "$tmp/consumer-pc-static" $static_libs || fail "linking with pkg-config --libs --static"
check_consumer consumer-pc "$tmp/consumer-pc"
check_consumer consumer-pc-static "$tmp/consumer-pc-static"

# One line on stderr naming $2, exit 1, for the command "${@:3}".
expect_one_error() {
  local what=$1 needle=$2 status=0 err
  shift 2
  err=$("$@" 2>&1 >/dev/null) || status=$?
  [ "$status" -eq 1 ] || fail "$what: exit $status, not 1: $err"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "$what: more than one line: $err"
  grep -qF -- "$needle" <<<"$err" || fail "$what: the error does not name $needle: $err"
  echo "  $what: $err"
}

step "the installed binary without its assets"
mv "$assets" "$tmp/assets-aside"
if [ -d "$installed_assets" ]; then
  # A Sleight installed with the build's own prefix: the lookup rightly
  # falls back on it, so the error cannot show here (it can on CI's fresh
  # machine); the empty SLEIGHT_ASSETS below still gives it.
  echo "  $installed_assets exists: the prefix without share/sleight uses it"
  out=$(cd "$tmp" && "$prefix/bin/consumer-pc" "$tmp/db") || fail "consumer-pc: $out"
  grep -qx "assets: $installed_assets" <<<"$out" || fail "consumer-pc did not fall back on $installed_assets: $out"
else
  expect_one_error "no share/sleight" "$assets/rig/right.glb: missing asset" \
    "$prefix/bin/sleight" render --out "$tmp/hand.png"
  expect_one_error "no share/sleight (consumer)" "$assets/rig/right.glb: missing asset" \
    "$prefix/bin/consumer-pc" "$tmp/db"
fi
SLEIGHT_ASSETS=$tmp/assets-aside "$prefix/bin/sleight" render --out "$tmp/hand.png" ||
  fail "SLEIGHT_ASSETS did not override the lookup"
mkdir "$tmp/empty"
expect_one_error "SLEIGHT_ASSETS naming an empty folder" "$tmp/empty/rig/right.glb: missing asset" \
  env SLEIGHT_ASSETS="$tmp/empty" "$prefix/bin/sleight" render --out "$tmp/hand.png"
expect_one_error "SLEIGHT_ASSETS naming no folder" \
  "$tmp/nowhere: SLEIGHT_ASSETS names a folder that does not exist" \
  env SLEIGHT_ASSETS="$tmp/nowhere" "$prefix/bin/sleight" render --out "$tmp/hand.png"
step "passed"
