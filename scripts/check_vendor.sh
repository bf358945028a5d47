#!/usr/bin/env bash
# vendor/rapier3d-f64 is exactly the published rapier3d-f64 release plus vendor/rapier3d-f64.patch:
# the release's .crate is fetched through cargo, checked against the crates.io checksum, unpacked,
# patched, and compared file by file with the vendored tree.
#
#   scripts/check_vendor.sh               check (what .ci/run does)
#   scripts/check_vendor.sh --write-patch rewrite vendor/rapier3d-f64.patch from the vendored tree
set -euo pipefail
cd "$(dirname "$0")/.."

name=rapier3d-f64
version=0.36.1
# The checksum crates.io publishes for the .crate (Cargo.lock recorded it before the patch).
sha256=f4588855e9c5451702147b5c6ddff4d93887f1e59c9504b6ac3571818f6ec3d2
vendored=vendor/$name
patch_file=vendor/$name.patch

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# This repository's Cargo.toml patches the release away, so its own `cargo fetch` never downloads
# it: fetch it for a throwaway package that depends on exactly that version.
mkdir -p "$work/fetch/src"
cat >"$work/fetch/Cargo.toml" <<TOML
[package]
name = "fetch-pristine-$name"
version = "0.0.0"
edition = "2021"

[dependencies]
$name = "=$version"
TOML
: >"$work/fetch/src/lib.rs"
(cd "$work/fetch" && cargo fetch --quiet)

cargo_home=${CARGO_HOME:-$HOME/.cargo}
crate_file=$(ls "$cargo_home"/registry/cache/*/"$name-$version.crate" 2>/dev/null | head -n 1 || true)
if [[ -z "$crate_file" ]]; then
    echo "check_vendor: cargo fetch left no $name-$version.crate under $cargo_home/registry/cache" >&2
    exit 1
fi
actual=$(sha256sum "$crate_file" | cut -d' ' -f1)
if [[ "$actual" != "$sha256" ]]; then
    echo "check_vendor: $crate_file has sha256 $actual, crates.io publishes $sha256" >&2
    exit 1
fi
mkdir "$work/pristine"
tar -xzf "$crate_file" -C "$work/pristine"
pristine=$work/pristine/$name-$version

if [[ "${1:-}" == "--write-patch" ]]; then
    # Paths relative to the crate root, for `patch -p1` run inside it.
    ln -s "$PWD/$vendored" "$work/pristine/b"
    mv "$pristine" "$work/pristine/a"
    status=0
    (cd "$work/pristine" && diff -ruN a b) >"$work/raw.patch" || status=$?
    if [[ $status -gt 1 ]]; then
        echo "check_vendor: diff failed" >&2
        exit 1
    fi
    # Without the file times, so an unchanged patch rewrites to the same bytes.
    sed -E 's/^(---|\+\+\+) ([^\t]+)\t.*/\1 \2/' "$work/raw.patch" >"$patch_file"
    echo "wrote $patch_file ($(grep -c '^+++ ' "$patch_file") files)"
    exit 0
fi

cp -a "$pristine" "$work/expected"
if ! (cd "$work/expected" && patch -p1 --quiet --fuzz=0 --no-backup-if-mismatch) <"$patch_file"; then
    echo "check_vendor: $patch_file does not apply cleanly to the published $name $version" >&2
    exit 1
fi
if ! diff -r "$work/expected" "$vendored"; then
    echo "check_vendor: $vendored is not the published $name $version plus $patch_file" >&2
    exit 1
fi
echo "check_vendor: $vendored is the published $name $version plus $patch_file ($(grep -c '^+++ ' "$patch_file") files patched)"
