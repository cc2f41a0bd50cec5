#!/usr/bin/env bash
# README's test command. On a fresh machine it first installs what the tests need -- Mesa's
# software Vulkan driver (lavapipe) when no Vulkan driver is present, and a Python environment
# with VTK 9 and plyfile in .venv for the real-reader check -- then runs the whole test suite.
# Extra arguments go to cargo test.
set -euo pipefail
cd "$(dirname "$0")/.."

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

if ! ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1 || ! ldconfig -p | grep -q 'libvulkan.so.1'; then
  echo "scripts/test.sh: installing mesa-vulkan-drivers libvulkan1" >&2
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq mesa-vulkan-drivers libvulkan1 >/dev/null
fi

if ! .venv/bin/python -c 'import vtk, plyfile' 2>/dev/null; then
  echo "scripts/test.sh: setting up .venv with vtk and plyfile" >&2
  python3 -m venv .venv
  .venv/bin/python -m pip install -q --disable-pip-version-check vtk plyfile
fi
export WGSPH_PYTHON="$PWD/.venv/bin/python"

# Mesa warns when this is unset.
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
  XDG_RUNTIME_DIR="$(mktemp -d)"
  export XDG_RUNTIME_DIR
fi

cargo test "$@"
