"""wgsph against SPlisHSPlasH on one dam break: wall time and the Martin & Moyce front error.

One description of the case (CASE below) is written as a wgsph scene for each wgsph setting and
as a SPlisHSPlasH scene; both codes run back to back, several times, on the same machine; both
outputs (SPlisHSPlasH's legacy VTK particle files, wgsph's VTU series) are read with VTK and the
surge front of each frame is measured as `wgsph validate` measures it: the third-farthest
particle within 0.2 a (and at least two spacings) of the floor plus half a spacing, Z = front /
a, T = t sqrt(2 g / a), against the bundled Martin & Moyce (1952) fronts; its RMS relative
error both on the measurements' own clock and with their clock origin fitted (one offset in T,
0 to 0.5, the one with the least error, as `wgsph validate` reports it); and how far each
fluid is compressed (the largest 99th percentile of rho / rho0 over the frames after the first,
over every particle and over those more than two spacings from the walls).

Run it through run.sh, which makes the environment. Arguments: --out DIR (default
out/peer_splishsplash), --repeats N (default 3), --wgsph PATH (the binary), --duration S;
--sweep N1,N2,... runs every code at a/N1, a/N2, ... particles across the column instead and
writes sweep.md, sweep.csv and sweep.png: front error (raw and clock-fitted) against wall time,
the cheapest run of each code within 5% and 3% by each error, and wgsph's cost at each of
SPlisHSPlasH's errors; --settings paper,paper_cfl,paper_viscous,paper_compact,paper_soft,tait,dfsph
picks wgsph's settings (default all seven; paper_viscous is the paper model with SPlisHSPlasH's
viscosity, so both codes simulate one fluid, paper_compact the same with a kernel support of 1.6
spacings instead of 2 and CFL 0.9, paper_soft the same with a third of the paper's stiffness);
--peer-viscosity NU sets that viscosity for SPlisHSPlasH, paper_viscous, paper_compact and
paper_soft (default its DamBreakModel's 0.01 m^2/s) and --peer-viscous-step SHARE SPlisHSPlasH's longest
step (SHARE spacing^2 / NU, default 0.1; 0: none); --remeasure measures the outputs an earlier run left in the same --out folder
again, with its recorded timings, instead of running.
"""

import argparse
import csv
import functools
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "validation" / "martin_moyce_1952_front_n2_2.csv"
# The front and the residual column are measured in bands this deep, over a, and at least
# two spacings (as src/measure/validation/martin_moyce.rs measure_band): the same depth at a/10 and
# finer, two layers of particles at coarser resolutions.
MEASURE_BAND = 0.2
MEASURE_BAND_MIN_SPACINGS = 2.0
# The measurements' clock origin is fitted over offsets 0 to CLOCK_MAX_OFFSET in T, this far
# apart (as src/measure/validation/martin_moyce.rs ClockFit).
CLOCK_MAX_OFFSET = 0.5
CLOCK_OFFSET_STEP = 0.001
# The row keys of the two errors, and how tables name them.
RAW, FITTED = "front RMS error (%)", "front RMS error, clock fitted (%)"
# The row key of the fluid's compression (compression() below).
COMPRESSION = "compression, largest 99th percentile of rho / rho0 - 1 (%)"
COMPRESSION_INSIDE = "the same, particles more than two spacings from the walls (%)"
# The interior compression leaves out the particles this many spacings from a wall (a kernel
# radius of the paper model).
COMPRESSION_WALL_SPACINGS = 2.0
ERRORS = ((RAW, "front error"), (FITTED, "front error with the clock origin fitted"))
# A wgsph run whose fluid away from the walls is compressed further than this (%) is not
# offered as reaching SPlisHSPlasH's accuracy: the front measure alone would not see it.
COMPRESSION_LIMIT = 10.0


def offered(row):
    """Whether a wgsph run may stand for the peer's accuracy: its interior compression, where
    measured, within COMPRESSION_LIMIT."""
    value = row.get(COMPRESSION_INSIDE)
    return value in (None, "") or float(value) <= COMPRESSION_LIMIT


def cheapest_within_a_point(ours, peer, err, cost):
    """The cheapest of wgsph's rows `ours` that may stand for the peer's accuracy (`offered`)
    with error `err` no more than a point above the peer row's; None if there is none."""
    within = [r for r in ours if offered(r) and r[err] <= peer[err] + 1.0]
    return min(within, key=lambda r: r[cost]) if within else None


# Yan's equation of state as the paper sets it (Pa; sound speed sqrt(3 k / rho0) = 9.95 m/s),
# and the paper_soft setting's, a third of it (5.5 m/s).
PAPER_STIFFNESS = 33000.0
SOFT_STIFFNESS = 10000.0

# The default scene's geometry (scenes/dam_break.toml): a column a = 0.15 m wide and 2a high in
# the corner of a 0.6 x 0.4 x 0.15 m tank, spacing 0.0125 m (12 x 24 x 12 = 3,456 particles).
CASE = {
    "tank": [0.6, 0.4, 0.15],
    "column": [0.15, 0.3, 0.15],
    "spacing": 0.0125,
    "rest_density": 1000.0,
    "gravity": 9.81,
    "duration": 0.2,
    # Output frames per second: the front is measured on each.
    "frame_rate": 100.0,
    # SPlisHSPlasH's column stands this far from every wall, as its own DamBreakModel scene's
    # does (there two diameters): its walls hold a resting fluid about a spacing off, and a
    # block placed half a spacing from them (as wgsph's) is blown apart in its first frames, or
    # swells where it touches the side walls. Its tank is wider by the two side gaps, so the
    # column keeps wgsph's 12 x 24 x 12 particles; its front is measured from the column's
    # back face.
    "peer_gap": 0.0125,
    # Its walls: `volume_maps` (Bender et al. 2019, as its DamBreakModel) or `akinci` samples.
    "peer_walls": "volume_maps",
    # Its standard viscosity (kinematic, m^2/s), as its DamBreakModel has it.
    "peer_viscosity": 0.01,
    # Its longest step as a share of spacing^2 / viscosity (peer_max_step below; 0: no cap).
    "peer_viscous_step": 0.1,
}

# SPlisHSPlasH's standard viscosity is explicit, and its CFL step does not look at it: a step
# longer than the diffusion limit (Morris et al. 1997: 0.125 h^2 / nu, h a spacing for its
# kernel) lets the viscous term grow without bound. CASE's `peer_viscous_step` caps its longest
# step at that share of spacing^2 / nu, a margin under Morris's 0.125 (docs/benchmarks.md,
# "SPlisHSPlasH on the same dam break", has what it changes).
PEER_MAX_STEP = 0.005


def peer_max_step(case):
    """SPlisHSPlasH's longest step: its DamBreakModel's 5 ms, or the viscous limit if shorter
    (none with a `peer_viscous_step` of 0)."""
    share = case["peer_viscous_step"]
    if share == 0.0:
        return PEER_MAX_STEP
    return min(PEER_MAX_STEP, share * case["spacing"] ** 2 / case["peer_viscosity"])


def wgsph_scenes(case):
    """The wgsph settings compared: name -> the scene's TOML text."""
    (lx, ly, lz), (ax, ay, az) = case["tank"], case["column"]
    s = case["spacing"]
    # About ten times the peak front speed sqrt(2 g 2a).
    c = round(10.0 * (2.0 * case["gravity"] * 2.0 * ax) ** 0.5, 1)
    common = f"""
[domain]
min = [0.0, 0.0, 0.0]
max = [{lx}, {ly}, {lz}]

[[fluid]]
min = [0.0, 0.0, 0.0]
max = [{ax}, {ay}, {az}]

[material]
rest_density = {case["rest_density"]}

[gravity]
acceleration = [0.0, -{case["gravity"]}, 0.0]

[camera]
position = [0.3, 0.35, 0.95]
target = [0.3, 0.12, 0.075]
fov_degrees = 45.0
width = 640
height = 360

[output]
png = false
gif = false
vtk = true
ply = false
restart_interval = 0
"""
    time_fixed = f"""
[time]
dt = 0.001
duration = {case["duration"]}
frame_rate = {case["frame_rate"]}
"""
    # Steps as long as the CFL condition allows (at `cfl`), up to 10 ms.
    def time_adaptive(cfl):
        return f"""
[time]
dt = 0.01
duration = {case["duration"]}
frame_rate = {case["frame_rate"]}
[time.adaptive]
cfl = {cfl}
"""

    time_cfl = time_adaptive(0.8)

    # The paper's model: Müller's kernels, Yan's equation of state, Müller's viscosity (its
    # dynamic viscosity mu, Pa s), and its impulse boundary.
    def paper_model(mu, kernel_radius_factor=2.0, stiffness=PAPER_STIFFNESS):
        return f"""
[particles]
spacing = {s}
kernel_radius_factor = {kernel_radius_factor}
[pressure]
method = "yan"
stiffness = {stiffness}
[viscosity]
method = "muller"
mu = {mu}
[boundary]
method = "impulse"
restitution = 0.3
"""

    paper_mu = 0.5
    return {
        # The paper's model as the default scene has it.
        "wgsph paper WCSPH (impulse walls, 1 ms)": f"""
name = "peer_paper"
{paper_model(paper_mu)}{time_fixed}{common}""",
        # The same model with steps as long as the CFL condition allows (at 0.8) instead of
        # 1 ms: the fixed step is shorter than its sound speed needs at coarse spacings, and
        # too long at fine ones (at a/34 it breaks the CFL condition).
        "wgsph paper WCSPH (impulse walls, CFL 0.8)": f"""
name = "peer_paper_cfl"
{paper_model(paper_mu)}{time_cfl}{common}""",
        # The same model and steps with the peer's fluid: Müller's viscosity at SPlisHSPlasH's
        # kinematic viscosity (CASE's `peer_viscosity`, its DamBreakModel's 0.01 m^2/s unless
        # --peer-viscosity says otherwise), so that both codes simulate one fluid. The adaptive
        # step keeps to the viscous limit as well (wgsph's [time.adaptive]).
        f"wgsph paper WCSPH, the peer's viscosity (nu = {case['peer_viscosity']} m^2/s, impulse walls, CFL 0.8)": f"""
name = "peer_paper_viscous"
{paper_model(case["peer_viscosity"] * case["rest_density"])}{time_cfl}{common}""",
        # The same fluid with a compact kernel: a support of 1.6 spacings (about 17 neighbours
        # within it against 34 at 2) and CFL 0.9: cheaper steps, a little more front error.
        f"wgsph paper WCSPH, the peer's viscosity, compact kernel (support 1.6 spacings, CFL 0.9)": f"""
name = "peer_paper_compact"
{paper_model(case["peer_viscosity"] * case["rest_density"], 1.6)}{time_adaptive(0.9)}{common}""",
        # The same fluid with a softer equation of state (SOFT_STIFFNESS, sound speed 5.5 m/s
        # against 9.95): longer CFL steps, at the price of a fluid compressed further (the
        # tables' compression column).
        f"wgsph paper WCSPH, the peer's viscosity, soft equation of state (k = {SOFT_STIFFNESS:.0f} Pa, CFL 0.8)": f"""
name = "peer_paper_soft"
{paper_model(case["peer_viscosity"] * case["rest_density"], 2.0, SOFT_STIFFNESS)}{time_cfl}{common}""",
        # The validated model of scenes/martin_moyce.toml.
        f"wgsph Tait c = {c} m/s (dummy walls, CFL 0.4)": f"""
name = "peer_tait"
[particles]
spacing = {s}
kernel = "wendland"
[pressure]
method = "tait"
speed_of_sound = {c}
[viscosity]
method = "artificial"
alpha = 0.05
[boundary]
method = "dummy_particles"
[time]
dt = 0.001
duration = {case["duration"]}
frame_rate = {case["frame_rate"]}
[time.adaptive]
cfl = 0.4
{common}""",
        # The DFSPH scenes' set-up: Wendland, lattice walls holding their own pressure.
        "wgsph DFSPH 0.1% (Wendland, walls of their own pressure, CFL 0.5, <= 5 ms)": f"""
name = "peer_dfsph"
[particles]
spacing = {s}
kernel = "wendland"
[pressure]
method = "dfsph"
density_tolerance = 0.001
divergence_tolerance = 0.001
[viscosity]
method = "artificial"
alpha = 0.05
speed_of_sound = {c}
[boundary]
method = "particles"
sampling = "lattice"
pressure = "solved"
[time]
dt = 0.005
duration = {case["duration"]}
frame_rate = {case["frame_rate"]}
[time.adaptive]
cfl = 0.5
{common}""",
    }


def splishsplash_scene(case, models):
    """SPlisHSPlasH's DFSPH set up as its own DamBreakModel scene is: volume-map walls
    (Bender et al. 2019) on the inverted unit box, CFL steps up to 5 ms or its viscosity's
    limit if shorter (peer_max_step), its standard viscosity, density error 0.05% and
    divergence error 0.1% (its unit is %)."""
    (lx, ly, lz), (ax, ay, az) = case["tank"], case["column"]
    s, gap = case["spacing"], case["peer_gap"]
    return {
        "Configuration": {
            "particleRadius": 0.5 * s,
            "numberOfStepsPerRenderUpdate": 1,
            "simulationMethod": 4,
            "gravitation": [0.0, -case["gravity"], 0.0],
            "timeStepSize": 0.001,
            "cflMethod": 1,
            "cflFactor": 1,
            "cflMaxTimeStepSize": peer_max_step(case),
            "stopAt": case["duration"],
            "enableVTKExport": True,
            "enablePartioExport": False,
            "enableRigidBodyVTKExport": False,
            "dataExportFPS": case["frame_rate"],
            "particleAttributes": "velocity;density",
            "boundaryHandlingMethod": {"volume_maps": 2, "akinci": 0}[case["peer_walls"]],
            "DFSPH": {
                "minIterations": 2,
                "maxIterations": 100,
                "maxError": 0.05,
                "maxIterationsV": 100,
                "maxErrorV": 0.1,
                "enableDivergenceSolver": True,
            },
        },
        "Materials": [
            {
                "id": "Fluid",
                "density0": case["rest_density"],
                "viscosityMethod": 1,
                "Standard viscosity": {"viscosity": case["peer_viscosity"]},
            }
        ],
        "RigidBodies": [
            {
                "geometryFile": str(models / "UnitBox.obj"),
                "translation": [0.5 * lx, 0.5 * ly, 0.5 * lz + gap],
                "rotationAxis": [1, 0, 0],
                "rotationAngle": 0,
                "scale": [lx, ly, lz + 2.0 * gap],
                "isDynamic": False,
                "isWall": True,
                "mapInvert": True,
                "mapThickness": 0.0,
                # Its volume map's cells keep their size in spacings at every resolution.
                "mapResolution": [max(1, round(n * 0.0125 / s)) for n in (40, 30, 15)],
            }
        ],
        # Its blocks put the first particle a spacing inside `start` and stop a spacing short
        # of `end`: these bounds give wgsph's 12 x 24 x 12 lattice, `peer_gap` off the back
        # wall, the floor and both side walls.
        "FluidBlocks": [
            {
                "denseMode": 0,
                "start": [gap - 0.5 * s, gap - 0.5 * s, gap - 0.5 * s],
                "end": [gap + ax + 0.5 * s, gap + ay + 0.5 * s, gap + az + 0.5 * s],
            }
        ],
    }


def read_frame(path):
    """(positions, densities) of the particles in one frame file; densities None where the
    file has none."""
    import vtk

    if path.suffix == ".vtu":
        reader = vtk.vtkXMLUnstructuredGridReader()
    else:
        reader = vtk.vtkUnstructuredGridReader()
        reader.ReadAllScalarsOn()
        reader.ReadAllVectorsOn()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    points = grid.GetPoints()
    if points is None:
        raise SystemExit(f"{path}: no points")
    from vtk.util.numpy_support import vtk_to_numpy

    density = grid.GetPointData().GetArray("density")
    return (
        vtk_to_numpy(points.GetData()).astype(float),
        None if density is None else vtk_to_numpy(density).astype(float),
    )


def compression(frames, case, tank_max):
    """How far the fluid is compressed: the largest over the frames after the first of the
    99th percentile of rho / rho0, less 1 (the first frame is the set-up, before any step of
    SPlisHSPlasH's), over every particle and over those more than COMPRESSION_WALL_SPACINGS
    spacings from every wall of the tank (0 to tank_max), where a boundary model's own density
    near the walls does not count; (None, None) where a frame has no densities."""
    whole, inside = 0.0, 0.0
    away = COMPRESSION_WALL_SPACINGS * case["spacing"]
    for points, density in frames[1:]:
        if density is None:
            return None, None
        ratio = density / case["rest_density"]
        whole = max(whole, float(np.percentile(ratio, 99.0)) - 1.0)
        to_wall = np.minimum(points, np.asarray(tank_max) - points).min(axis=1)
        interior = ratio[to_wall > away]
        if len(interior):
            inside = max(inside, float(np.percentile(interior, 99.0)) - 1.0)
    return whole, inside


def front_of(points, case, back=0.0):
    """The surge front over a and the residual column over a, as `wgsph validate` measures
    them (bands 0.2 a and at least two spacings deep), from `back`, where the column's back face stood."""
    s, a = case["spacing"], case["column"][0]
    band = max(MEASURE_BAND * a, MEASURE_BAND_MIN_SPACINGS * s)
    x, y = points[:, 0] - back, points[:, 1]
    floor = np.sort(x[y < band])[::-1]
    front = (floor[2] if len(floor) > 2 else (floor[0] if len(floor) else 0.0)) + 0.5 * s
    near_back = y[x < band]
    column = (near_back.max() if len(near_back) else 0.0) + 0.5 * s
    return front / a, column / a


@functools.cache
def measured_fronts():
    """The bundled measurements as (T, Z) rows, read once (the clock fit compares with them
    hundreds of times a run); callers do not modify the array."""
    rows = []
    for line in DATA.read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#") or line.startswith("T"):
            continue
        t, z = (float(v) for v in line.split(","))
        rows.append((t, z))
    return np.array(rows)


def rms_error(samples, case, offset=0.0):
    """RMS relative error of the simulated front against every measured point it reaches, and
    how many; with `offset`, each measurement at T is compared with the simulation at T - offset."""
    a, g = case["column"][0], case["gravity"]
    big_t = np.array([t for t, _ in samples]) * (2.0 * g / a) ** 0.5
    z = np.array([f for _, f in samples])
    data = measured_fronts()
    shifted = data[:, 0] - offset
    keep = shifted <= big_t[-1]
    if not keep.any():
        return float("inf"), 0
    simulated = np.interp(shifted[keep], big_t, z)
    measured = data[keep, 1]
    return float(np.sqrt(np.mean(((simulated - measured) / measured) ** 2))), int(keep.sum())


def clock_fitted_error(samples, case):
    """(error, offset): the least RMS relative error over the clock offsets tried, and its
    offset in T; the experiment's release took a time the simulations, released at once, do not."""
    steps = round(CLOCK_MAX_OFFSET / CLOCK_OFFSET_STEP)
    fits = ((rms_error(samples, case, k * CLOCK_OFFSET_STEP)[0], k * CLOCK_OFFSET_STEP) for k in range(steps + 1))
    return min(fits, key=lambda fit: fit[0])


def wgsph_frames(out):
    """(time, file) of each frame of a wgsph run's VTU series."""
    import xml.etree.ElementTree as ET

    series = next(out.glob("*.pvd"))
    frames = []
    for item in ET.parse(series).getroot().iter("DataSet"):
        frames.append((float(item.get("timestep")), out / item.get("file")))
    return frames


def splishsplash_frames(out, case):
    """(time, file) of each frame SPlisHSPlasH exported: frame k (from 1) is at (k - 1) / fps."""
    files = sorted(
        (out / "vtk").glob("ParticleData_Fluid_*.vtk"),
        key=lambda p: int(p.stem.rsplit("_", 1)[1]),
    )
    return [
        ((int(p.stem.rsplit("_", 1)[1]) - 1) / case["frame_rate"], p) for p in files
    ]


def own_account(code, run_out, log):
    """(steps, the code's own timing of its run in seconds) as each reports it: wgsph's run.json
    (its whole run after start-up: steps and outputs), SPlisHSPlasH's summed SimStep timer."""
    if code == "wgsph":
        run = json.loads((run_out / "run.json").read_text())
        return run["steps"], run["wall_time_s"]
    average = total = None
    for line in log.read_text().splitlines():
        if line.startswith("Average time: SimStep:"):
            average = float(line.split(":")[2].split()[0])
        elif line.startswith("Time sum: SimStep:"):
            total = float(line.split(":")[2].split()[0])
    if average is None or total is None:
        raise SystemExit(f"{log}: no SimStep timings")
    return round(total / average), total / 1e3


def splash_command(splash, case, run_out, scene):
    return [
        splash,
        "--no-gui",
        "--no-initial-pause",
        "--stopAt",
        str(case["duration"]),
        "--output-dir",
        run_out,
        scene,
    ]


def timed(command, env=None, log=None, allow_failure=False):
    """The command's wall time; None when it fails and `allow_failure`."""
    start = time.perf_counter()
    with open(log, "w") if log else open(os.devnull, "w") as sink:
        result = subprocess.run(command, env=env, stdout=sink, stderr=subprocess.STDOUT)
    elapsed = time.perf_counter() - start
    if result.returncode != 0 and allow_failure:
        return None
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(map(str, command))} failed ({result.returncode}); see {log}")
    return elapsed


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=REPO / "out" / "peer_splishsplash")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--wgsph", type=Path, default=REPO / "target" / "release" / "wgsph")
    parser.add_argument("--splash", type=Path, required=True)
    parser.add_argument("--models", type=Path, required=True)
    parser.add_argument("--duration", type=float, default=CASE["duration"])
    parser.add_argument("--peer-gap", type=float, default=CASE["peer_gap"])
    parser.add_argument("--peer-walls", choices=["volume_maps", "akinci"], default=CASE["peer_walls"])
    parser.add_argument(
        "--peer-viscosity",
        type=float,
        default=CASE["peer_viscosity"],
        metavar="M2_PER_S",
        help="SPlisHSPlasH's standard (kinematic) viscosity, and wgsph's with --settings "
        "paper_viscous, paper_compact and paper_soft; SPlisHSPlasH's longest step follows it",
    )
    parser.add_argument(
        "--peer-viscous-step",
        type=float,
        default=CASE["peer_viscous_step"],
        metavar="SHARE",
        help="SPlisHSPlasH's longest step as a share of spacing^2 / viscosity, under 0.125 "
        "(Morris et al. 1997); 0: no cap, its CFL step alone (up to 5 ms)",
    )
    parser.add_argument(
        "--sweep",
        type=str,
        default=None,
        metavar="N1,N2,...",
        help="the accuracy-for-time sweep: every code at a/N1, a/N2, ... particles across the "
        "column (SPlisHSPlasH's gap off the walls a spacing at each)",
    )
    parser.add_argument(
        "--remeasure",
        action="store_true",
        help="measure an earlier run's outputs in --out again (its timings from its peer.csv or "
        "sweep.csv) instead of running the codes",
    )
    parser.add_argument(
        "--settings",
        type=str,
        default=",".join(SETTINGS),
        help=f"the wgsph settings to run, a comma list of {', '.join(SETTINGS)} (default all)",
    )
    return parser.parse_args()


# wgsph's settings, by their scenes' name suffixes.
SETTINGS = ("paper", "paper_cfl", "paper_viscous", "paper_compact", "paper_soft", "tait", "dfsph")


def case_runs(case, out, models, settings=SETTINGS):
    """The runs of one case: name -> (code, scene file), the scenes written into out; of
    wgsph's settings, those named (by the scene name's suffix, SETTINGS)."""
    runs = {}
    for name, text in wgsph_scenes(case).items():
        scene_name = text.split('"')[1]
        if scene_name.removeprefix("peer_") not in settings:
            continue
        path = out / (scene_name + ".toml")
        path.write_text(text)
        runs[name] = ("wgsph", path)
    peer_scene = out / "splishsplash_dam_break.json"
    peer_scene.write_text(json.dumps(splishsplash_scene(case, models), indent=2))
    runs[PEER] = ("splash", peer_scene)
    return runs


# The name SPlisHSPlasH's runs go by in tables and plots (its settings are in peer_label).
PEER = "SPlisHSPlasH DFSPH"


def peer_settings(case, one_spacing=True):
    """SPlisHSPlasH's walls and step, as the tables name them (with the step's cap in ms when
    the case has `one_spacing`)."""
    share = case["peer_viscous_step"]
    cap = f"<= min(5 ms, {share} spacing^2 / nu)" if share > 0.0 else "<= 5 ms"
    if one_spacing and share > 0.0:
        cap += f" = {peer_max_step(case) * 1e3:.3g} ms"
    walls = case["peer_walls"].replace("_", " ")
    return f"{walls}, CFL {cap}, nu = {case['peer_viscosity']} m^2/s"


def peer_label(case):
    return (
        f"SPlisHSPlasH DFSPH 0.05% ({peer_settings(case)}, "
        f"column {case['peer_gap']} m off the walls, tank {case['tank'][2] + 2 * case['peer_gap']:.4g} m wide)"
    )


def run_case(runs, case, out, args, env, peer_env):
    """Runs every run of the case `args.repeats` times, back to back, round after round (an
    untimed SPlisHSPlasH run first builds its boundary cache); returns (wall times, own
    accounts, failures) per run name. A wgsph run its watchdog stops counts as a failure."""
    times = {name: [] for name in runs}
    own = {name: [] for name in runs}
    failed = {}
    # SPlisHSPlasH keeps its walls' volume map in a cache beside the scene; an untimed first
    # run builds it, as a user's first run would, and the timed runs find it.
    peer_scene = next(scene for code, scene in runs.values() if code == "splash")
    print(f"SPlisHSPlasH: building its boundary cache (untimed), spacing {case['spacing']}", file=sys.stderr)
    timed(
        splash_command(args.splash, case, out / "runs" / "splishsplash_cache", peer_scene),
        peer_env,
        out / "splishsplash_cache.log",
    )
    # Back to back, round after round, so a change in the machine's load falls on every code.
    for round_index in range(args.repeats):
        for name, (code, scene) in runs.items():
            if name in failed:
                continue
            run_out = out / "runs" / scene.stem
            log = out / f"{scene.stem}.log"
            if code == "wgsph":
                command = [args.wgsph, "run", scene, "--out", run_out, "--quiet"]
                elapsed = timed(command, env, log, allow_failure=True)
            else:
                command = splash_command(args.splash, case, run_out, scene)
                elapsed = timed(command, peer_env, log)
            if elapsed is None:
                failed[name] = log.read_text().strip().splitlines()[-1:]
                print(f"{name}: failed at spacing {case['spacing']}: {failed[name]}", file=sys.stderr)
                continue
            times[name].append(elapsed)
            own[name].append(own_account(code, run_out, log))
            print(
                f"round {round_index + 1}/{args.repeats}: {name}: {elapsed:.2f} s",
                file=sys.stderr,
            )
    return times, own, failed


def recorded_timings(runs, rows):
    """(wall times, own accounts, failures) of an earlier run of these runs, from its CSV rows:
    each run's fastest, median and slowest wall time and its steps and own timing; a run with no
    row counts as failed."""
    times, own, failed = {}, {}, {}
    for name in runs:
        row = next((r for r in rows if r["run"] == name), None)
        if row is None:
            failed[name] = ["in the earlier run (it has no row in its CSV)"]
            continue
        times[name] = [float(row[k]) for k in ("fastest (s)", "wall time median (s)", "slowest (s)")]
        own[name] = [(int(row["steps"]), float(row["own timing median (s)"]))]
    return times, own, failed


def read_rows(path):
    if not path.exists():
        raise SystemExit(f"--remeasure: {path} is missing; run without --remeasure first")
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# The row key of a run's count of rounds in which it took less wall time than SPlisHSPlasH's
# run of the same round ("k/n"), for a paired view of the noisy timings.
ROUNDS_FASTER = "rounds faster than SPlisHSPlasH"


def rounds_faster(times, name):
    """'k/n': in k of the n rounds run `name` took less wall time than SPlisHSPlasH's run of
    that round; '' for SPlisHSPlasH itself or where the rounds do not pair up."""
    mine, peer = times.get(name, []), times.get(PEER, [])
    if name == PEER or not peer or len(mine) != len(peer):
        return ""
    return f"{sum(a < b for a, b in zip(mine, peer))}/{len(mine)}"


def measure_case(runs, case, out, times, own, failed, earlier=None):
    """One row per run that finished: its timings and its front error; and each run's fronts.
    With `earlier` (the rows of an earlier run being measured again) the paired round counts
    come from those rows."""
    rows = []
    fronts = {}
    for name, (code, scene) in runs.items():
        if name in failed:
            continue
        run_out = out / "runs" / scene.stem
        frames = wgsph_frames(run_out) if code == "wgsph" else splishsplash_frames(run_out, case)
        if not frames:
            raise SystemExit(f"{name}: no frames in {run_out}")
        back = 0.0 if code == "wgsph" else case["peer_gap"]
        states = [read_frame(f) for _, f in frames]
        particles = len(states[0][0])
        samples = [(t, front_of(points, case, back)) for (t, _), (points, _) in zip(frames, states)]
        tank = list(case["tank"])
        if code != "wgsph":
            # SPlisHSPlasH's tank is wider across (z) by the column's gap on either side.
            tank[2] += 2.0 * case["peer_gap"]
        compressed, compressed_inside = compression(states, case, tank)
        fronts[name] = samples
        fronts_only = [(t, z) for t, (z, _) in samples]
        error, points = rms_error(fronts_only, case)
        fitted, offset = clock_fitted_error(fronts_only, case)
        ts = times[name]
        rows.append(
            {
                "run": name,
                "spacing (m)": case["spacing"],
                "particles": particles,
                "wall time median (s)": statistics.median(ts),
                "fastest (s)": min(ts),
                "slowest (s)": max(ts),
                "wall time per simulated second (s)": statistics.median(ts) / case["duration"],
                "steps": own[name][-1][0],
                "own timing median (s)": statistics.median(t for _, t in own[name]),
                RAW: 100.0 * error,
                "measured points": points,
                FITTED: 100.0 * fitted,
                "clock offset (T)": offset,
                COMPRESSION: "" if compressed is None else 100.0 * compressed,
                COMPRESSION_INSIDE: "" if compressed_inside is None else 100.0 * compressed_inside,
                ROUNDS_FASTER: rounds_faster(times, name)
                if earlier is None
                else next((r.get(ROUNDS_FASTER, "") for r in earlier if r["run"] == name), ""),
            }
        )
    return rows, fronts


def seconds(value):
    """A time in seconds to three significant figures, so that sub-second runs still compare."""
    return f"{value:.2f}" if value < 10 else f"{value:.1f}" if value < 100 else f"{value:.0f}"


def percent(value):
    """A table cell for a percentage that may be missing (a CSV from before it was measured)."""
    return "-" if value in (None, "") else f"{float(value):.1f}%"


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def main():
    args = parse_args()
    if not args.peer_viscosity > 0.0:
        raise SystemExit(f"--peer-viscosity: {args.peer_viscosity} m^2/s; it must be above 0")
    if not 0.0 <= args.peer_viscous_step <= 0.125:
        raise SystemExit(
            f"--peer-viscous-step: {args.peer_viscous_step}; valid: 0 (no cap) to 0.125"
        )
    case = dict(
        CASE,
        duration=args.duration,
        peer_gap=args.peer_gap,
        peer_walls=args.peer_walls,
        peer_viscosity=args.peer_viscosity,
        peer_viscous_step=args.peer_viscous_step,
    )
    args.models = args.models.resolve()
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    peer_env = dict(env, LD_PRELOAD="/lib/x86_64-linux-gnu/libGLdispatch.so.0")
    peer_env.setdefault("OMP_NUM_THREADS", str(os.cpu_count() or 1))
    settings = [s.strip() for s in args.settings.split(",") if s.strip()]
    unknown = set(settings) - set(SETTINGS)
    if unknown:
        raise SystemExit(f"--settings: unknown {sorted(unknown)}; valid: {', '.join(SETTINGS)}")
    args.settings = settings
    if args.sweep:
        sweep(args, case, out, env, peer_env)
        return

    runs = case_runs(case, out, args.models, args.settings)
    if args.remeasure:
        earlier = read_rows(out / "peer.csv")
        for r in earlier:
            if r["run"] == peer_label(case):
                r["run"] = PEER
        times, own, failed = recorded_timings(runs, earlier)
    else:
        earlier = None
        times, own, failed = run_case(runs, case, out, args, env, peer_env)
    if failed:
        raise SystemExit(f"runs failed: {failed}")
    rows, fronts = measure_case(runs, case, out, times, own, failed, earlier=earlier)
    for r in rows:
        if r["run"] == PEER:
            r["run"] = peer_label(case)
    fronts = {peer_label(case) if k == PEER else k: v for k, v in fronts.items()}
    write_csv(out / "peer.csv", rows)
    with open(out / "fronts.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["run", "t", "T", "Z_front", "H_column"])
        a, g = case["column"][0], case["gravity"]
        for name, samples in fronts.items():
            for t, (z, h) in samples:
                writer.writerow([name, f"{t:.5f}", f"{t * (2 * g / a) ** 0.5:.4f}", f"{z:.4f}", f"{h:.4f}"])

    table = [
        f"{case['duration']} s of the dam break, {args.repeats} runs of each, back to back; "
        f"OMP_NUM_THREADS={peer_env['OMP_NUM_THREADS']} for SPlisHSPlasH",
        "",
        "| run | particles | steps | wall time, median (fastest - slowest) | its own timing | per simulated second | against SPlisHSPlasH's | front RMS error | clock fitted (offset T) | compression (largest 99th percentile of rho / rho0, less 1): every particle / more than two spacings from the walls |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    cost = "wall time per simulated second (s)"
    peer = next((r for r in rows if r["run"] == peer_label(case)), None)
    for r in rows:
        ratio = f"{r[cost] / peer[cost]:.2f}x" if peer else "-"
        if r.get(ROUNDS_FASTER):
            ratio += f" (faster in {r[ROUNDS_FASTER]} rounds)"
        table.append(
            f"| {r['run']} | {r['particles']:,} | {r['steps']:,} | {seconds(r['wall time median (s)'])} s "
            f"({seconds(r['fastest (s)'])} - {seconds(r['slowest (s)'])}) | {seconds(r['own timing median (s)'])} s | "
            f"{seconds(r[cost])} s | {ratio} | {r[RAW]:.2f}% | "
            f"{r[FITTED]:.2f}% ({r['clock offset (T)']:.3f}) | {percent(r.get(COMPRESSION))} / "
            f"{percent(r.get(COMPRESSION_INSIDE))} |"
        )
    if peer:
        table += ["", equal_accuracy_verdict([r for r in rows if r is not peer], peer, cost)]
    text = "\n".join(table) + "\n"
    (out / "peer.md").write_text(text)
    print(text)
    plot(out, fronts, rows, case)


def equal_accuracy_verdict(rows, peer, cost):
    """One sentence: the cheapest of wgsph's `rows` whose raw front error is within a point of
    SPlisHSPlasH's `peer` row (of those `offered`), and its cost against SPlisHSPlasH's."""
    condition = (
        f"within a point of SPlisHSPlasH's raw front error ({peer[RAW]:.2f}%) with its fluid "
        f"compressed by at most {COMPRESSION_LIMIT:.0f}% away from the walls"
    )
    best = cheapest_within_a_point(rows, peer, RAW, cost)
    if best is None:
        return f"No wgsph run came {condition}."
    rounds = f", faster in {best[ROUNDS_FASTER]} rounds" if best.get(ROUNDS_FASTER) else ""
    return (
        f"The cheapest wgsph run {condition} is {best['run']} ({best[RAW]:.2f}%, "
        f"{seconds(best[cost])} s per simulated second against {seconds(peer[cost])} s): "
        f"{best[cost] / peer[cost]:.2f} times SPlisHSPlasH's wall time{rounds}."
    )


def sweep(args, case, out, env, peer_env):
    """Every code at each resolution: front error against wall time per simulated second, the
    cheapest run of each code within 5% and 3%, and wgsph's cost at each of SPlisHSPlasH's
    errors (its cheapest run within a point of it)."""
    a = case["column"][0]
    counts = [int(n) for n in args.sweep.split(",")]
    earlier = read_rows(out / "sweep.csv") if args.remeasure else None
    rows = []
    failures = []
    for n in counts:
        s = a / n
        case_n = dict(case, spacing=s, peer_gap=s)
        out_n = out / f"a_over_{n}"
        out_n.mkdir(parents=True, exist_ok=True)
        runs = case_runs(case_n, out_n, args.models, args.settings)
        mine = None if earlier is None else [r for r in earlier if int(r["a over spacing"]) == n]
        if mine is not None:
            times, own, failed = recorded_timings(runs, mine)
        else:
            times, own, failed = run_case(runs, case_n, out_n, args, env, peer_env)
        failures += [(n, name, why) for name, why in failed.items()]
        case_rows, _ = measure_case(runs, case_n, out_n, times, own, failed, earlier=mine)
        for r in case_rows:
            rows.append(dict({"a over spacing": n}, **r))
    write_csv(out / "sweep.csv", rows)
    text = sweep_table(rows, failures, case, args, peer_env)
    (out / "sweep.md").write_text(text)
    print(text)
    plot_sweep(out, rows, case)


def sweep_table(rows, failures, case, args, peer_env):
    cost = "wall time per simulated second (s)"
    lines = [
        f"{case['duration']} s of the dam break at each resolution, {args.repeats} runs of each, "
        f"back to back; OMP_NUM_THREADS={peer_env['OMP_NUM_THREADS']} for SPlisHSPlasH "
        f"({peer_settings(case, one_spacing=False)}, its column a spacing off the walls)",
        "",
        "| run | a / spacing | particles | steps | wall time, median (fastest - slowest) | per simulated second | front RMS error | clock fitted (offset T) | compression: every particle / away from the walls |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['run']} | {r['a over spacing']} | {r['particles']:,} | {r['steps']:,} | "
            f"{seconds(r['wall time median (s)'])} s ({seconds(r['fastest (s)'])} - {seconds(r['slowest (s)'])}) | "
            f"{seconds(r[cost])} s | {r[RAW]:.2f}% | {r[FITTED]:.2f}% ({r['clock offset (T)']:.3f}) | "
            f"{percent(r.get(COMPRESSION))} / {percent(r.get(COMPRESSION_INSIDE))} |"
        )
    for n, name, why in failures:
        lines.append(f"| {name} | {n} | | | stopped: {' '.join(why)} | | | | |")
    for err, what in ERRORS:
        lines += ["", f"The cheapest run of each code within each {what}:", ""]
        lines += ["| run | within 5% | within 3% |", "|---|---|---|"]
        for name in dict.fromkeys(r["run"] for r in rows):
            cells = []
            for target in (5.0, 3.0):
                within = [r for r in rows if r["run"] == name and r[err] <= target]
                if within:
                    best = min(within, key=lambda r: r[cost])
                    cells.append(f"a/{best['a over spacing']}: {seconds(best[cost])} s per simulated second ({best[err]:.2f}%)")
                else:
                    cells.append("not reached")
            lines.append(f"| {name} | {cells[0]} | {cells[1]} |")
        lines += [
            "",
            f"At each of SPlisHSPlasH's errors ({what}), wgsph's cheapest run no more than a point worse "
            f"(of those compressed by at most {COMPRESSION_LIMIT:.0f}% away from the walls):",
            "",
            "| SPlisHSPlasH run | its error | its cost per simulated second | wgsph's cheapest within a point | its cost | wgsph / SPlisHSPlasH |",
            "|---|---:|---:|---|---:|---:|",
        ]
        ours = [r for r in rows if r["run"] != PEER]
        peers = [r for r in rows if r["run"] == PEER]
        for peer in peers:
            best = cheapest_within_a_point(ours, peer, err, cost)
            if best:
                lines.append(
                    f"| a/{peer['a over spacing']} | {peer[err]:.2f}% | {seconds(peer[cost])} s | "
                    f"{best['run']}, a/{best['a over spacing']} ({best[err]:.2f}%) | {seconds(best[cost])} s | "
                    f"{best[cost] / peer[cost]:.2f} |"
                )
            else:
                lines.append(f"| a/{peer['a over spacing']} | {peer[err]:.2f}% | {seconds(peer[cost])} s | none | | |")
        lines += [
            "",
            f"At each resolution, wgsph's cheapest run there no more than a point worse than "
            f"SPlisHSPlasH's ({what}; the same particles, compressed by at most "
            f"{COMPRESSION_LIMIT:.0f}% away from the walls):",
            "",
            "| a / spacing | SPlisHSPlasH's error | its cost per simulated second | wgsph's cheapest within a point | its error | its cost | wgsph / SPlisHSPlasH | rounds in which it was faster |",
            "|---:|---:|---:|---|---:|---:|---:|---:|",
        ]
        for peer in peers:
            n = peer["a over spacing"]
            best = cheapest_within_a_point([r for r in ours if r["a over spacing"] == n], peer, err, cost)
            if best:
                lines.append(
                    f"| {n} | {peer[err]:.2f}% | {seconds(peer[cost])} s | {best['run']} | "
                    f"{best[err]:.2f}% | {seconds(best[cost])} s | {best[cost] / peer[cost]:.2f} | "
                    f"{best.get(ROUNDS_FASTER) or '-'} |"
                )
            else:
                lines.append(f"| {n} | {peer[err]:.2f}% | {seconds(peer[cost])} s | none | | | | |")
    return "\n".join(lines) + "\n"


def log_time_axis(ax):
    """Wall time per simulated second along x on a log scale, labelled at 1, 2 and 5 of each
    decade, so that a range under a decade still reads."""
    from matplotlib.ticker import LogLocator, NullFormatter, ScalarFormatter

    ax.set_xlabel("wall time per simulated second (s, log scale)")
    ax.set_xscale("log")
    ax.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())


def plot_sweep(out, rows, case):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cost = "wall time per simulated second (s)"
    fig, axes = plt.subplots(1, 2, figsize=(14, 6.5), sharey=True)
    for ax, (err, what) in zip(axes, ERRORS):
        for name in dict.fromkeys(r["run"] for r in rows):
            mine = sorted((r for r in rows if r["run"] == name), key=lambda r: r[cost])
            ax.plot([r[cost] for r in mine], [r[err] for r in mine], "o-", label=name)
            for r in mine:
                ax.annotate(
                    f"a/{r['a over spacing']}",
                    (r[cost], r[err]),
                    textcoords="offset points",
                    xytext=(4, 4),
                    fontsize=8,
                )
        for target in (5.0, 3.0):
            ax.axhline(
                target,
                color="grey",
                linestyle=":",
                linewidth=1,
                label="the 5% and 3% targets" if target == 5.0 else None,
            )
        ax.set_title(f"{what[0].upper()}{what[1:]}")
        ax.set_ylabel("front RMS error against Martin & Moyce (%)")
        log_time_axis(ax)
    # Below both panels, where it hides no point.
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8)
    fig.suptitle(f"Dam break, {case['duration']} s: front error against wall time, each code at each resolution")
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    fig.savefig(out / "sweep.png", dpi=110)


def plot(out, fronts, rows, case):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a, g = case["column"][0], case["gravity"]
    # The legend below both plots, one line per run and the measurements: room for it.
    legend_height = 0.18 * (len(fronts) + 1) + 0.2
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5 + legend_height))
    data = measured_fronts()
    t_end = case["duration"] * (2 * g / a) ** 0.5
    data = data[data[:, 0] <= t_end]
    left.plot(data[:, 0], data[:, 1], "ko", label="Martin & Moyce (1952), measured")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (name, samples) in enumerate(fronts.items()):
        big_t = [t * (2 * g / a) ** 0.5 for t, _ in samples]
        left.plot(big_t, [z for _, (z, _) in samples], color=colours[k], label=name)
    left.set_title("Surge front of the dam break")
    left.set_xlabel("T = t sqrt(2g/a) (dimensionless)")
    left.set_ylabel("Z = front / a (dimensionless)")
    for k, r in enumerate(rows):
        right.plot(
            r["wall time per simulated second (s)"],
            r[RAW],
            "o",
            color=colours[k],
            markersize=8,
        )
        right.plot(
            r["wall time per simulated second (s)"],
            r[FITTED],
            "o",
            markerfacecolor="none",
            color=colours[k],
            markersize=8,
        )
    right.set_title("Front error against wall time\n(filled: on the measurements' clock; open: its origin fitted)")
    right.set_ylabel("front RMS error against Martin & Moyce (%)")
    log_time_axis(right)
    fig.legend(loc="lower center", ncol=1, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, legend_height / (5 + legend_height), 1, 1))
    fig.savefig(out / "peer.png", dpi=110)


if __name__ == "__main__":
    main()
