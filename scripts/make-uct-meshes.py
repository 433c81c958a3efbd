#!/usr/bin/env python3
"""Writes the meshes of examples/uct_from_stl/: the UCT specimen (a cylinder,
diameter 50 mm, height 100 mm, base at z = 0, as a binary STL) and the two
loading plates (80 x 80 x 10 mm boxes below and above it, as ASCII STL), in
millimetres, as a CAD tool would export them. Usage:

    scripts/make-uct-meshes.py [output folder]   (default: examples/uct_from_stl)

The output depends only on this script, so tests/cli/uct_meshes_up_to_date.sh
can regenerate it and compare byte for byte."""
import math
import os
import struct
import sys

SEGMENTS = 256  # facets around the cylinder: area within 1e-4 of the circle's


def cylinder(radius, height, segments):
    """Closed, outward triangles of a cylinder along z with its base at z = 0."""
    ring = [(radius * math.cos(2 * math.pi * i / segments), radius * math.sin(2 * math.pi * i / segments))
            for i in range(segments)]
    tris = []
    for i in range(segments):
        (x0, y0), (x1, y1) = ring[i], ring[(i + 1) % segments]
        tris.append(((x0, y0, 0.0), (x1, y1, height), (x0, y0, height)))
        tris.append(((x0, y0, 0.0), (x1, y1, 0.0), (x1, y1, height)))
        tris.append(((0.0, 0.0, height), (x0, y0, height), (x1, y1, height)))  # top, facing +z
        tris.append(((0.0, 0.0, 0.0), (x1, y1, 0.0), (x0, y0, 0.0)))  # bottom, facing -z
    return tris


def box(lo, hi):
    """Closed, outward triangles of an axis-aligned box."""
    def corner(i, j, k):
        return (hi[0] if i else lo[0], hi[1] if j else lo[1], hi[2] if k else lo[2])
    quads = [  # each counter-clockwise seen from outside
        (corner(0, 0, 0), corner(0, 1, 0), corner(1, 1, 0), corner(1, 0, 0)),  # -z
        (corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1)),  # +z
        (corner(0, 0, 0), corner(1, 0, 0), corner(1, 0, 1), corner(0, 0, 1)),  # -y
        (corner(0, 1, 0), corner(0, 1, 1), corner(1, 1, 1), corner(1, 1, 0)),  # +y
        (corner(0, 0, 0), corner(0, 0, 1), corner(0, 1, 1), corner(0, 1, 0)),  # -x
        (corner(1, 0, 0), corner(1, 1, 0), corner(1, 1, 1), corner(1, 0, 1)),  # +x
    ]
    tris = []
    for a, b, c, d in quads:
        tris.append((a, b, c))
        tris.append((a, c, d))
    return tris


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    ux, uy, uz, vx, vy, vz = bx - ax, by - ay, bz - az, cx - ax, cy - ay, cz - az
    n = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    length = math.sqrt(sum(c * c for c in n))
    return tuple(c / length for c in n)


def write_binary(path, tris, name):
    header = f"binary STL {name}, unit mm, made by scripts/make-uct-meshes.py".encode().ljust(80, b" ")
    with open(path, "wb") as f:
        f.write(header[:80])
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", *normal(t)))
            for v in t:
                f.write(struct.pack("<3f", *v))
            f.write(struct.pack("<H", 0))


def write_ascii(path, tris, name):
    with open(path, "w", newline="\n") as f:
        f.write(f"solid {name}\n")
        for t in tris:
            f.write("  facet normal {:.6g} {:.6g} {:.6g}\n    outer loop\n".format(*normal(t)))
            for v in t:
                f.write("      vertex {:.9g} {:.9g} {:.9g}\n".format(*v))
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "examples", "uct_from_stl")
    os.makedirs(out, exist_ok=True)
    write_binary(os.path.join(out, "specimen.stl"), cylinder(25.0, 100.0, SEGMENTS), "specimen")
    write_ascii(os.path.join(out, "bottom_plate.stl"), box((-40.0, -40.0, -10.0), (40.0, 40.0, 0.0)), "bottom_plate")
    write_ascii(os.path.join(out, "top_plate.stl"), box((-40.0, -40.0, 100.0), (40.0, 40.0, 110.0)), "top_plate")


if __name__ == "__main__":
    main()
