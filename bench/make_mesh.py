#!/usr/bin/env python3
"""Writes a cube-sphere control mesh as OBJ, for the benchmarks.

Each of the cube's 6 sides is an N x N grid of quads (default N = 183: 200,934 quads and
200,936 vertices), welded along the cube's edges and projected onto the unit sphere. Every
vertex has valence 4 except the cube's 8 corners, which have valence 3, so the mesh has both
kinds of patch. Closed, genus 0, faces counter-clockwise seen from outside. The output is the
same byte for byte on every run.

    python3 bench/make_mesh.py OUT.obj [--grid N]
"""
import argparse
import math
import sys


def lattice_index(n):
    """Numbers the points of the cube's surface lattice {0..n}^3; returns (index map, points)."""
    index = {}
    points = []
    for i in range(n + 1):
        for j in range(n + 1):
            for k in range(n + 1):
                if 0 < i < n and 0 < j < n and 0 < k < n:
                    continue  # inside the cube
                index[(i, j, k)] = len(points)
                points.append((i, j, k))
    return index, points


def side_faces(n, index):
    """Yields each quad as 4 zero-based vertex indices, counter-clockwise seen from outside."""
    for axis in range(3):
        b, c = (axis + 1) % 3, (axis + 2) % 3
        for level in (0, n):
            # On the +axis side e_b x e_c points outwards; on the -axis side swap the two.
            u_axis, v_axis = (b, c) if level == n else (c, b)
            for u in range(n):
                for v in range(n):
                    quad = []
                    for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = [0, 0, 0]
                        p[axis], p[u_axis], p[v_axis] = level, u + du, v + dv
                        quad.append(index[tuple(p)])
                    yield quad


def sphere_point(p, n):
    x, y, z = (2.0 * t / n - 1.0 for t in p)
    r = math.sqrt(x * x + y * y + z * z)
    return x / r, y / r, z / r


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", help="OBJ file to write")
    parser.add_argument("--grid", type=int, default=183, help="quads per side of each cube face")
    args = parser.parse_args()
    if args.grid < 1:
        parser.error("--grid must be at least 1")

    n = args.grid
    index, points = lattice_index(n)
    faces = 6 * n * n
    with open(args.output, "w", encoding="ascii", newline="\n") as out:
        out.write(f"# cube-sphere: 6 x {n} x {n} quads, {len(points)} vertices, "
                  f"8 of valence 3\n")
        out.writelines("v %.7f %.7f %.7f\n" % sphere_point(p, n) for p in points)
        out.writelines("f %d %d %d %d\n" % tuple(i + 1 for i in q) for q in side_faces(n, index))
    print(f"{args.output}: {faces} faces, {len(points)} vertices", file=sys.stderr)


if __name__ == "__main__":
    main()
