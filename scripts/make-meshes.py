#!/usr/bin/env python3
"""Writes the meshes the shipped scenes use (assets/meshes/), so no third-party model is needed.

Each is a closed surface, its triangles wound counter-clockwise seen from outside:
  box.obj       the unit cube [0, 1]^3;
  cylinder.obj  radius 1, from y = 0 to y = 1, SEGMENTS sides;
  glass.obj     a drinking glass as a lathe of its profile (a thick wall and a heavy base),
                0.08 m across and 0.12 m tall, its base on y = 0.

Run from the repository's root: python3 scripts/make-meshes.py
"""

import math
import os

SEGMENTS = 64
HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets", "meshes")


def write_obj(name, vertices, triangles, comment):
    path = os.path.join(HERE, name + ".obj")
    with open(path + ".tmp", "w") as f:
        f.write(f"# {comment}\n# Written by scripts/make-meshes.py.\n")
        for v in vertices:
            f.write("v {:.9g} {:.9g} {:.9g}\n".format(*v))
        for t in triangles:
            f.write("f {} {} {}\n".format(*(i + 1 for i in t)))
    os.replace(path + ".tmp", path)
    print(f"assets/meshes/{name}.obj: {len(vertices)} vertices, {len(triangles)} triangles")


def box():
    vertices = [(i & 1, (i >> 1) & 1, (i >> 2) & 1) for i in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    triangles = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
    return vertices, triangles


def lathe(profile):
    """The surface swept by turning `profile` (a list of (radius, y), from the axis at the
    bottom, round the outside, back to the axis at the top) about the y axis."""
    vertices, triangles = [], []
    rings = []
    for r, y in profile:
        if r == 0.0:
            rings.append([len(vertices)] * SEGMENTS)
            vertices.append((0.0, y, 0.0))
        else:
            ring = []
            for k in range(SEGMENTS):
                a = 2.0 * math.pi * k / SEGMENTS
                ring.append(len(vertices))
                vertices.append((r * math.cos(a), y, -r * math.sin(a)))
            rings.append(ring)
    for lower, upper in zip(rings, rings[1:]):
        for k in range(SEGMENTS):
            a, b = lower[k], lower[(k + 1) % SEGMENTS]
            c, d = upper[k], upper[(k + 1) % SEGMENTS]
            for t in ((a, b, d), (a, d, c)):
                if len(set(t)) == 3:
                    triangles.append(t)
    return vertices, triangles


def main():
    os.makedirs(HERE, exist_ok=True)
    write_obj("box", *box(), "The unit cube [0, 1]^3.")
    write_obj(
        "cylinder",
        *lathe([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]),
        f"A cylinder of radius 1 from y = 0 to y = 1, {SEGMENTS} sides.",
    )
    # Outer wall up to the rim, over the rim, down the inside to the inner floor.
    glass = [
        (0.0, 0.0), (0.040, 0.0), (0.040, 0.120), (0.034, 0.120),
        (0.034, 0.016), (0.0, 0.016),
    ]
    write_obj("glass", *lathe(glass), "A drinking glass, 0.08 m across and 0.12 m tall.")


if __name__ == "__main__":
    main()
