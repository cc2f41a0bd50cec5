#!/usr/bin/env bash
# ParaView opens what wgsph writes: a tiny run's particle and surface-mesh .pvd series are
# loaded with Debian's ParaView (pvpython, headless under xvfb-run), every time step checked,
# and the mesh rendered to OUT/paraview.png. Installs paraview python3-paraview xvfb xauth when
# missing (needs root then); not part of the test command, as ParaView is a large install.
#
#   bash scripts/paraview-check.sh [OUT]     (default OUT: out/paraview-check)
set -euo pipefail
cd "$(dirname "$0")/.."
out="$(realpath -m "${1:-out/paraview-check}")"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
if ! command -v pvpython >/dev/null || ! command -v xvfb-run >/dev/null; then
  echo "paraview-check: installing paraview python3-paraview xvfb xauth" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq paraview python3-paraview xvfb xauth >/dev/null
fi
cargo build --release --quiet
rm -rf "$out"
./target/release/wgsph run tests/scenes/tiny.toml --quiet --frames 3 --outputs vtk,surface --out "$out"
xvfb-run -a pvpython tests/paraview_check.py "$out" tiny 3
echo "paraview-check: ParaView opened both series of $out"
