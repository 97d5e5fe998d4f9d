#!/usr/bin/env bash
# Regenerate docs/rerun_viewer.png: the rerun viewer (rerun-sdk==0.36.3, headless, software
# Vulkan through Mesa's llvmpipe) on the recording of examples/rerun_view.toml, the thesis wing
# at 30 deg forward sweep with composite case 1 skins, deformed by its divergence mode over the
# undeformed ghost, with the lattice, the box lift and the U_D plots.
#
# Needs: Debian's mesa-vulkan-drivers and libvulkan1 (apt-get install -y mesa-vulkan-drivers
# libvulkan1), the virtualenv of tools/ci/readback.sh ($WINGDIV_CI_VENV, default
# $HOME/.cache/wingdiv-ci-venv, created by that script), and the wingdiv binary
# ($WINGDIV_BIN, default $CARGO_TARGET_DIR/debug/wingdiv, built here if missing).
# Usage: tools/ci/screenshot.sh [OUT.png]   (default docs/rerun_viewer.png)
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-docs/rerun_viewer.png}"
venv="${WINGDIV_CI_VENV:-$HOME/.cache/wingdiv-ci-venv}"
target="${CARGO_TARGET_DIR:-$HOME/.cache/wingdiv-target}"
bin="${WINGDIV_BIN:-$target/debug/wingdiv}"
port="${WINGDIV_SCREENSHOT_PORT:-9913}"

fail() {
  echo "screenshot: FAIL: $*" >&2
  exit 1
}
[ -x "$venv/bin/python" ] || fail "no virtualenv at $venv: run tools/ci/readback.sh first"
rerun_bin=$("$venv/bin/python" -c 'import pathlib, rerun_cli; print(pathlib.Path(rerun_cli.__file__).parent / "rerun")') ||
  fail "no rerun-sdk in $venv"
[ -x "$rerun_bin" ] || fail "no rerun binary at $rerun_bin"
if [ ! -x "$bin" ]; then
  CARGO_TARGET_DIR="$target" cargo build -p wingdiv_cli --locked || fail "cargo build -p wingdiv_cli"
fi
[ -e /usr/share/vulkan/icd.d/lvp_icd.x86_64.json ] || ls /usr/share/vulkan/icd.d/*lvp* >/dev/null 2>&1 ||
  fail "no llvmpipe Vulkan driver: apt-get install -y mesa-vulkan-drivers libvulkan1"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/wingdiv-screenshot.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
"$bin" study examples/rerun_view.toml --out "$tmp/out" >"$tmp/study.log" 2>&1 || {
  cat "$tmp/study.log" >&2
  fail "wingdiv study examples/rerun_view.toml"
}

# No X server: the viewer renders off-screen and writes the PNG (2x the window size).
export XDG_CONFIG_HOME="$tmp/xdg-config" XDG_DATA_HOME="$tmp/xdg-data" XDG_CACHE_HOME="$tmp/xdg-cache"
export RUST_LOG=warn # fewer notification toasts in the picture
"$rerun_bin" analytics disable >/dev/null 2>&1 || true
(
  unset DISPLAY WAYLAND_DISPLAY
  timeout 300 "$rerun_bin" "$tmp/out/study.rrd" --headless --bind 127.0.0.1 --port "$port" \
    --window-size 1280x800 --screenshot-to "$tmp/shot.png"
) >"$tmp/viewer.log" 2>&1 || {
  cat "$tmp/viewer.log" >&2
  fail "the rerun viewer did not write a screenshot"
}
[ -s "$tmp/shot.png" ] || fail "the viewer exited without a screenshot"

# Downscale to the window size (the viewer writes 2560x1600), PNG-optimised, under 600 KB.
"$venv/bin/python" - "$tmp/shot.png" "$out" <<'PY'
import sys
from PIL import Image
src, dst = sys.argv[1], sys.argv[2]
im = Image.open(src).convert("RGB")
im = im.resize((im.width // 2, im.height // 2), Image.LANCZOS)
im.save(dst, optimize=True)
print(f"{dst}: {im.width}x{im.height}")
PY
size=$(stat -c %s "$out")
echo "screenshot: $out, $size bytes"
[ "$size" -le 614400 ] || echo "screenshot: warning: $out is over 600 KB" >&2
