#!/usr/bin/env bash
# Fetches the default rig, the WebXR generic hand (MIT), into assets/rig/:
# npm package @webxr-input-profiles/assets, pinned, checked by SHA-256.
# Idempotent: does nothing when both files are there with the right hashes.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dest="$here/assets/rig"
version=1.0.20
tarball_sha=30df2a2268220fc0d0e034bed1550aabdd7a2500573c5216f64fc70d59c3d91e
declare -A file_sha=(
  [left.glb]=bc67783144944ea1cda54d9247885825ea5fb9d4651469fe7d00be517a5c2b87
  [right.glb]=291790c14f7f88a7f9bd35330c47392ed8e8d395ae6728f4bb7089f1bc1f2b96
)

have_all() {
  for f in "${!file_sha[@]}"; do
    [ -f "$dest/$f" ] || return 1
    echo "${file_sha[$f]}  $dest/$f" | sha256sum --quiet -c - >/dev/null 2>&1 || return 1
  done
}
have_all && exit 0

command -v npm >/dev/null || { echo "fetch-rig: npm is needed to fetch the rig (apt-get install npm)" >&2; exit 1; }
cache="${XDG_CACHE_HOME:-$HOME/.cache}/sleight"
mkdir -p "$cache" "$dest"
tgz="$cache/webxr-input-profiles-assets-$version.tgz"
if [ ! -f "$tgz" ] || ! echo "$tarball_sha  $tgz" | sha256sum --quiet -c - >/dev/null 2>&1; then
  echo "fetch-rig: downloading @webxr-input-profiles/assets@$version (94 MB, once)" >&2
  rm -f "$tgz"
  (cd "$cache" && npm pack --silent "@webxr-input-profiles/assets@$version" >/dev/null)
  echo "$tarball_sha  $tgz" | sha256sum --quiet -c - || { echo "fetch-rig: $tgz has the wrong SHA-256" >&2; rm -f "$tgz"; exit 1; }
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tar -xzf "$tgz" -C "$tmp" package/dist/profiles/generic-hand/left.glb package/dist/profiles/generic-hand/right.glb
for f in "${!file_sha[@]}"; do
  src="$tmp/package/dist/profiles/generic-hand/$f"
  echo "${file_sha[$f]}  $src" | sha256sum --quiet -c - || { echo "fetch-rig: $f has the wrong SHA-256" >&2; exit 1; }
  cp "$src" "$dest/.$f.tmp" && mv "$dest/.$f.tmp" "$dest/$f"
done
echo "fetch-rig: rig in $dest" >&2
