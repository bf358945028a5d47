#!/usr/bin/env bash
# Builds the ViSP oracle (tests/visp/oracle.cpp) with g++ against Debian's ViSP 3.5.0 packages
# (scripts/visp/install.sh installs them) into $CARGO_TARGET_DIR/visp/visp_oracle (default
# target/visp/visp_oracle) and prints the binary's path. Called by .ci/run before `make test`;
# the Rust comparison tests run that binary.
#
# Debian's libvisp-{core,vs,robot,visual-features}-dev ship no pkg-config file (visp.pc comes
# with the libvisp-dev metapackage, which pulls every ViSP module), so without `pkg-config visp`
# the four libraries are named here; the headers are in the multiarch include directory g++
# searches by default. ViSP's headers include OpenCV's: `pkg-config --cflags opencv4`.
set -euo pipefail
cd "$(dirname "$0")/../.."
src=tests/visp/oracle.cpp
target_dir="${CARGO_TARGET_DIR:-target}"
case "$target_dir" in
    /*) ;;
    *) target_dir="$PWD/$target_dir" ;;
esac
out="$target_dir/visp/visp_oracle"

die() {
    echo "visp/build: $*" >&2
    exit 1
}
command -v g++ >/dev/null 2>&1 || die "g++ is missing (run scripts/visp/install.sh as root)"
command -v pkg-config >/dev/null 2>&1 || die "pkg-config is missing (run scripts/visp/install.sh as root)"
pkg-config --exists opencv4 || die "pkg-config finds no opencv4 (ViSP's headers include OpenCV's); run scripts/visp/install.sh as root"

if pkg-config --exists visp; then
    visp_flags=$(pkg-config --cflags --libs visp)
    how="pkg-config visp $(pkg-config --modversion visp)"
else
    multiarch=$(g++ -print-multiarch 2>/dev/null || true)
    for lib in visp_core visp_vs visp_robot visp_visual_features; do
        found=""
        for d in "/usr/lib/$multiarch" /usr/lib /usr/local/lib; do
            if [ -e "$d/lib$lib.so" ]; then found=yes; break; fi
        done
        [ -n "$found" ] || die "lib$lib.so not found under /usr/lib/$multiarch, /usr/lib or /usr/local/lib (run scripts/visp/install.sh as root)"
    done
    visp_flags="-lvisp_vs -lvisp_visual_features -lvisp_robot -lvisp_core"
    how="Debian's libvisp-*-dev (no visp.pc): $visp_flags"
fi
opencv_flags=$(pkg-config --cflags opencv4)

mkdir -p "$(dirname "$out")"
tmp="$out.tmp.$$"
trap 'rm -f "$tmp"' EXIT
# -ffp-contract=off: no fused multiply-add beyond what the ViSP libraries themselves do, so the
# oracle's own arithmetic (the twist transform, the sign and pixel scaling) rounds as written.
# shellcheck disable=SC2086
g++ -std=c++17 -O2 -ffp-contract=off -Wall -Wextra -Werror -o "$tmp" "$src" $opencv_flags $visp_flags \
    || die "g++ failed on $src ($how)"
mv -f "$tmp" "$out"
trap - EXIT
"$out" --help >/dev/null || die "$out was built but does not run"
echo "visp/build: built with $how"
echo "$out"
