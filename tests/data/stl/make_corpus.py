#!/usr/bin/env python3
"""Writes the STL test corpus of this folder: broken files that must each be
refused with a clear message and exit code 2 (tests/cli/stl_corpus.sh), and a
few unusual but valid ones. Run it from anywhere; it writes next to itself."""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def cube(size=10.0):
    """Closed, outward triangles of the cube [0, size]^3, two per face."""
    s = size
    c = [(x, y, z) for z in (0, s) for y in (0, s) for x in (0, s)]  # index = x + 2y + 4z
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for a, b, cc, d in quads:
        tris.append((c[a], c[b], c[cc]))
        tris.append((c[a], c[cc], c[d]))
    return tris


def ascii_stl(tris, name="cube", fmt="{:.9g}"):
    out = [f"solid {name}"]
    for t in tris:
        out.append("facet normal 0 0 0\n outer loop")
        for v in t:
            out.append(" vertex " + " ".join(fmt.format(c) for c in v))
        out.append(" endloop\nendfacet")
    out.append(f"endsolid {name}\n")
    return "\n".join(out)


def binary_stl(tris, header=b"test corpus", count=None):
    data = header.ljust(80, b" ")[:80] + struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        data += struct.pack("<3f", 0.0, 0.0, 0.0)
        for v in t:
            data += struct.pack("<3f", *v)
        data += struct.pack("<H", 0)
    return data


def write(name, content):
    mode = "wb" if isinstance(content, bytes) else "w"
    with open(os.path.join(HERE, name), mode, **({} if mode == "wb" else {"newline": "\n"})) as f:
        f.write(content)


good = binary_stl(cube())
# Broken: each must give a clear error and exit code 2.
write("empty.stl", b"")
write("truncated_binary.stl", good[: 84 + 50 * 5 + 17])
write("count_lies.stl", binary_stl(cube(), count=10))  # 12 triangles follow
write("huge_count.stl", binary_stl(cube()[:2], count=0xFFFFFFFF))
nan_tris = cube()
nan_tris[3] = (nan_tris[3][0], (float("nan"), 0.0, 0.0), nan_tris[3][2])
write("nan_binary.stl", binary_stl(nan_tris))
write("nan_ascii.stl", ascii_stl(cube()).replace(" vertex 10 10 10", " vertex 10 nan 10", 1))
write("not_stl.txt", "This is a parts list, not a mesh.\nbolt M8 x 40: 4\nplate 80 x 80 x 10: 2\n")
write("two_vertices.stl", ascii_stl(cube()).replace(" vertex 0 0 0\n", "", 1))
write("not_a_number.stl", ascii_stl(cube()).replace(" vertex 10 10 10", " vertex 10 1O 10", 1))
write("open_cube.stl", ascii_stl(cube()[:-1]))  # one triangle missing: a hole
flipped = cube()
flipped[5] = (flipped[5][0], flipped[5][2], flipped[5][1])
write("misoriented_cube.stl", ascii_stl(flipped))
write("flat.stl", ascii_stl([((0, 0, 0), (1, 0, 0), (0, 1, 0)), ((0, 0, 0), (0, 1, 0), (1, 0, 0))]))
# Valid but unusual: must be read.
write("inside_out_cube.stl", ascii_stl([(a, c, b) for a, b, c in cube()]))
write("solid_header_binary.stl", binary_stl(cube(), header=b"solid cube exported with a text-like header"))
