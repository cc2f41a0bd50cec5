"""What an animation user gets in Blender: imports a run's PLY files with Blender's own importer
and checks each against its header (every vertex and face arrives, the mesh is valid).

    blender -b --python scripts/blender-check.py -- OUT_DIR

OUT_DIR is a run's folder (`wgsph run SCENE --outputs ply,surface`). Checks the last frame of
ply/ (the particles, a point cloud) and of surface/ (the fluid surface mesh); exits 1 on a
mismatch. Tested with Debian's Blender 3.4.
"""

import os
import sys

import bpy


def header_counts(path):
    counts = {}
    with open(path, "rb") as ply:
        for raw in ply:
            line = raw.decode("ascii", "replace").strip()
            if line.startswith("element "):
                _, name, count = line.split()
                counts[name] = int(count)
            if line == "end_header":
                return counts
    raise SystemExit(f"{path}: no end_header")


def import_ply(path):
    bpy.ops.object.select_all(action="SELECT")
    bpy.ops.object.delete()
    if bpy.app.version >= (3, 6, 0):  # the importer moved to C++ in 3.6
        bpy.ops.wm.ply_import(filepath=path)
    else:
        bpy.ops.import_mesh.ply(filepath=path)
    objects = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    if len(objects) != 1:
        raise SystemExit(f"{path}: Blender made {len(objects)} mesh objects of it, expected 1")
    return objects[0].data


def last_ply(folder):
    names = sorted(n for n in os.listdir(folder) if n.endswith(".ply"))
    if not names:
        raise SystemExit(f"{folder}: no .ply files")
    return os.path.join(folder, names[-1])


def main():
    args = sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else []
    if len(args) != 1:
        raise SystemExit("usage: blender -b --python scripts/blender-check.py -- OUT_DIR")
    out = args[0]
    failures = 0
    for series, kind in (("ply", "particles"), ("surface", "surface mesh")):
        folder = os.path.join(out, series)
        if not os.path.isdir(folder):
            print(f"blender-check: {folder} absent, skipped")
            continue
        path = last_ply(folder)
        expected = header_counts(path)
        mesh = import_ply(path)
        got = {"vertex": len(mesh.vertices), "face": len(mesh.polygons)}
        want = {"vertex": expected.get("vertex", 0), "face": expected.get("face", 0)}
        invalid = mesh.validate(verbose=False)
        ok = got == want and not invalid
        failures += not ok
        print(
            f"blender-check: {kind} {path}: {got['vertex']} vertices, {got['face']} faces "
            f"(file: {want['vertex']}, {want['face']}); "
            f"{'valid' if not invalid else 'Blender had to repair it'}: {'ok' if ok else 'MISMATCH'}"
        )
    sys.exit(1 if failures else 0)


main()
