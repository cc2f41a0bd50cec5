#!/usr/bin/env bash
# wgsph against SPlisHSPlasH (its own Python bindings, run headless) on the default dam break:
# wall time and the Martin & Moyce front error of each, back to back on this machine.
#
#   bash benches/splishsplash/run.sh [--repeats N] [--duration S] [--out DIR]
#                                    [--peer-gap METRES] [--peer-walls volume_maps|akinci] [--peer-viscosity M2_PER_S]
#                                    [--peer-viscous-step SHARE]
#                                    [--sweep N1,N2,...] [--settings paper,paper_cfl,paper_viscous,paper_compact,paper_soft,tait,dfsph]
#
# Makes benches/splishsplash/.venv (pysplishsplash 2.19.0, VTK, NumPy, Matplotlib), builds
# wgsph (release), and writes DIR/peer.md, peer.csv, fronts.csv and peer.png (default
# out/peer_splishsplash). Time it on a quiet machine: SPlisHSPlasH's OpenMP threads slow down
# many times over when anything else runs.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
venv="${WGSPH_PEER_VENV:-$here/.venv}"

if ! "$venv/bin/python" -c "import pysplishsplash, vtk, numpy, matplotlib" 2>/dev/null \
    && ! LD_PRELOAD=/lib/x86_64-linux-gnu/libGLdispatch.so.0 \
        "$venv/bin/python" -c "import pysplishsplash, vtk, numpy, matplotlib" 2>/dev/null; then
    echo "peer: making $venv" >&2
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet "pysplishsplash==2.19.0" vtk numpy matplotlib
fi
# Its bundled GL dispatch library crashes at import unless the system's is loaded first.
if [ ! -e /lib/x86_64-linux-gnu/libGLdispatch.so.0 ]; then
    echo "peer: /lib/x86_64-linux-gnu/libGLdispatch.so.0 is missing: apt-get install libglvnd0" >&2
    exit 1
fi
(cd "$repo" && cargo build --release --quiet)
exec "$venv/bin/python" "$here/compare.py" \
    --wgsph "$repo/target/release/wgsph" \
    --splash "$venv/bin/splash" \
    --models "$venv/bin/data/models" \
    "$@"
