#!/usr/bin/env python3
"""Write the benchmarks' grid meshes as triangle lists for `fxraster raster` (docs/outputs.md).

  scripts/grid-mesh.py flat OUT.txt      the flat window-space grid of BM_GridMesh8192
                                         (run with --window --size 1024x1024)
  scripts/grid-mesh.py gouraud OUT.txt   the perspective-correct Gouraud clip-space mesh of
                                         BM_GouraudClipMesh8192 (run with --size 1024x1024)

Both are 1024x1024, 64x64 cells, 8192 triangles, built with the formulas of
bench/bench_raster.cpp and written as the FP32 values the C++ benchmark uses (every number
printed with 9 significant digits, which reads back to the same FP32), so that the CLI draws the
very triangles the benchmark draws. docs/performance.md gives the commands.
"""
import struct
import sys


def f32(v):
    return struct.unpack("f", struct.pack("f", v))[0]


def num(v):
    return "%.9g" % f32(v)


def jitter(i, j, k):
    h = ((i * 73856093) ^ (j * 19349663) ^ (k * 83492791)) & 0xFFFFFFFF
    h ^= h >> 16
    h = (h * 0x45D9F3B) & 0xFFFFFFFF
    h ^= h >> 16
    return ((h & 0xFFFF) / 65536.0 - 0.5) * 0.5


def flat(size=1024, cells=64):
    # bench_raster.cpp grid_mesh(): window space, FP32 arithmetic, flat colours from the id.
    step = f32(float(size) / float(cells))
    lines = []
    for j in range(cells):
        for i in range(cells):
            x0, y0 = f32(i * step), f32(j * step)
            x1, y1 = f32(x0 + step), f32(y0 + step)
            z = f32(0.25 + f32(f32(0.5 * float(i + j)) / float(2 * cells)))
            for (ax, ay, bx, by, cx, cy) in ((x0, y0, x1, y0, x1, y1), (x0, y0, x1, y1, x0, y1)):
                tid = len(lines)
                rgb = [((tid * k) & 0xFF) / 255.0 for k in (37, 91, 13)]
                zs = (z, f32(z * 0.5), z)
                vs = ((ax, ay), (bx, by), (cx, cy))
                fields = []
                for (vx, vy), vz in zip(vs, zs):
                    fields += [num(vx), num(vy), num(vz)]
                fields += ["%.17g" % c for c in rgb]
                lines.append(" ".join(fields))
    return lines


def gouraud(cells=64):
    n = cells + 1
    grid = {}
    for j in range(n):
        for i in range(n):
            inner = 0 < i < cells and 0 < j < cells
            u = (i + (jitter(i, j, 0) if inner else 0.0)) / cells
            v = (j + (jitter(i, j, 1) if inner else 0.0)) / cells
            w = 1.0 + 3.0 * u
            x, y = 2.0 * u - 1.0, 2.0 * v - 1.0
            grid[i, j] = [x * w, y * w, (0.25 + 0.5 * v) * w, w, u, v, 1.0 - u * v]
    lines = []
    for j in range(cells):
        for i in range(cells):
            for tri in (((i, j), (i + 1, j), (i + 1, j + 1)), ((i, j), (i + 1, j + 1), (i, j + 1))):
                lines.append(" ".join(num(c) for k in tri for c in grid[k]))
    return lines


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("flat", "gouraud"):
        sys.exit("usage: scripts/grid-mesh.py flat|gouraud OUT.txt")
    lines = flat() if sys.argv[1] == "flat" else gouraud()
    with open(sys.argv[2], "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
