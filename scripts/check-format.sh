#!/usr/bin/env bash
# Checks that every C++ file in the repository follows .clang-format
# (Google style, 90 columns), or with --fix rewrites the ones that do not.
# .ci/run calls it after ./build.sh test (which installs clang-format).
#
#   scripts/check-format.sh        exit 1 naming each file that differs
#   scripts/check-format.sh --fix  format them in place
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in
  "") fix=false ;;
  --fix) fix=true ;;
  *) echo "check-format.sh: unknown option '$1' (use --fix or nothing)" >&2; exit 2 ;;
esac
command -v clang-format >/dev/null || { echo "check-format.sh: clang-format is not installed (./build.sh installs it)" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.h' '*.cc')
if $fix; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format.sh: ${#bad[@]} of ${#files[@]} files do not follow .clang-format (scripts/check-format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format.sh: ${#files[@]} files follow .clang-format" >&2
