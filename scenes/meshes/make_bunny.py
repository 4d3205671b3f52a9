#!/usr/bin/env python3
"""Writes bunny.obj and bunny.ply: NOT the Stanford bunny, a stand-in small enough to ship.

A level-2 icosphere (162 vertices, 320 triangles, closed and consistently wound outward) with a
smooth radial bump pattern, scaled to sit on the floor (y = 0) of the example scene, with
per-vertex normals averaged from the faces. Deterministic: rerunning gives the same files.
bunny.ply is the same mesh as binary little-endian PLY, holding the OBJ's 6-decimal values as
float32 (ply_reader_test.cpp checks that both load to the same geometry).
"""
import math
import pathlib
import struct

CENTER = (0.35, 0.0, 0.25)  # the bottom of the blob touches y = 0
RADIUS = 0.2


def icosphere(levels):
    t = (1 + 5 ** 0.5) / 2
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
             (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    verts = [normalize(v) for v in verts]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        cache, out = {}, []

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                cache[key] = len(verts)
                verts.append(normalize(tuple((p + q) / 2 for p, q in zip(verts[a], verts[b]))))
            return cache[key]

        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            out += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = out
    return verts, faces


def normalize(v):
    n = math.sqrt(sum(x * x for x in v))
    return tuple(x / n for x in v)


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def main():
    unit, faces = icosphere(2)
    # Lumps: a smooth function of direction keeps the surface closed and star-shaped.
    pts = []
    for x, y, z in unit:
        r = 1 + 0.12 * math.sin(3 * x + 1) * math.cos(2 * z) + 0.08 * y
        pts.append((x * r, y * r * 0.85, z * r))
    low = min(p[1] for p in pts)
    pts = [(CENTER[0] + RADIUS * p[0], CENTER[1] + RADIUS * (p[1] - low), CENTER[2] + RADIUS * p[2])
           for p in pts]
    normals = [(0.0, 0.0, 0.0)] * len(pts)
    for a, b, c in faces:
        n = cross(sub(pts[b], pts[a]), sub(pts[c], pts[a]))  # area-weighted
        for i in (a, b, c):
            normals[i] = tuple(p + q for p, q in zip(normals[i], n))
    lines = ["# Stand-in for a bunny: a lumpy level-2 icosphere written by make_bunny.py",
             f"# {len(pts)} vertices, {len(faces)} triangles, closed, wound outward"]
    lines += ["v %.6f %.6f %.6f" % p for p in pts]
    lines += ["vn %.6f %.6f %.6f" % normalize(n) for n in normals]
    lines += ["f %d//%d %d//%d %d//%d" % (a + 1, a + 1, b + 1, b + 1, c + 1, c + 1)
              for a, b, c in faces]
    pathlib.Path(__file__).with_name("bunny.obj").write_text("\n".join(lines) + "\n")

    rounded = [tuple(float("%.6f" % x) for x in p) for p in pts]
    unit_normals = [tuple(float("%.6f" % x) for x in normalize(n)) for n in normals]
    header = ("ply\nformat binary_little_endian 1.0\n"
              "comment Stand-in for a bunny: a lumpy level-2 icosphere written by make_bunny.py\n"
              f"element vertex {len(pts)}\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\n"
              f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
    data = b"".join(struct.pack("<6f", *p, *n) for p, n in zip(rounded, unit_normals))
    data += b"".join(struct.pack("<B3i", 3, *f) for f in faces)
    pathlib.Path(__file__).with_name("bunny.ply").write_bytes(header.encode() + data)


if __name__ == "__main__":
    main()
