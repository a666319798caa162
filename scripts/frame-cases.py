#!/usr/bin/env python3
"""The triangle lists of the frame cosimulation (docs/rtl.md "Frame cosimulation",
docs/timing-validation.md): window-space lists (fxr/io/triangles.hpp, 12 fields: x y z three
times, then r g b) for a 256x256 framebuffer, from fixed seeds, so the files are reproducible:

    scripts/frame-cases.py rtl_ref/tests/frames

writes every case (the checked-in files are its output); --long N also writes N random lists of
2000 triangles each (long-NN.txt) for the longer set."""
import argparse
import os
import random

W = H = 256


def fmt(tris):
    out = []
    for t in tris:
        (a, b, c, col) = t
        f = [*a, *b, *c, *col]
        out.append(" ".join(("%.6g" % v) for v in f))
    return "\n".join(out) + "\n"


def col(r):
    return (round(r.random(), 3), round(r.random(), 3), round(r.random(), 3))


def z(r):
    return round(r.random(), 6)


def v(x, y, zz):
    return (x, y, zz)


def big(r):
    return [(v(-20.3, -10.7, 0.3), v(270.1, 30.2, 0.6), v(100.4, 275.9, 0.5), (1, 0.5, 0))]


def fullscreen(r):
    return [(v(0, 0, 0.5), v(256, 0, 0.5), v(256, 256, 0.5), (0.2, 0.4, 0.8)),
            (v(0, 0, 0.5), v(256, 256, 0.5), v(0, 256, 0.5), (0.8, 0.4, 0.2))]


def tiny(r, n=1500):
    tris = []
    for _ in range(n):
        cx, cy = r.uniform(2, W - 2), r.uniform(2, H - 2)
        s = r.uniform(0.5, 3.0)
        tris.append((v(cx, cy, z(r)), v(cx + s * r.uniform(0.3, 1), cy + s * r.uniform(-0.3, 0.3), z(r)),
                     v(cx + s * r.uniform(-0.3, 0.3), cy + s * r.uniform(0.3, 1), z(r)), col(r)))
    return tris


def slivers(r, n=300):
    tris = []
    for _ in range(n):
        x0, y0 = r.uniform(0, W), r.uniform(0, H)
        x1, y1 = r.uniform(0, W), r.uniform(0, H)
        t = r.uniform(0.2, 0.8)
        e = r.uniform(0.01, 0.6)
        dx, dy = x1 - x0, y1 - y0
        l = max((dx * dx + dy * dy) ** 0.5, 1e-3)
        x2 = x0 + t * dx - dy / l * e
        y2 = y0 + t * dy + dx / l * e
        tris.append((v(x0, y0, z(r)), v(x1, y1, z(r)), v(x2, y2, z(r)), col(r)))
    return tris


def needles(r, n=200):
    # Guard-band needles: one vertex far outside the viewport (inside the guard band of 2^13),
    # the other two close together inside it.
    tris = []
    for _ in range(n):
        fx = r.choice([-1, 1]) * r.uniform(1500, 7000) + W / 2
        fy = r.choice([-1, 1]) * r.uniform(1500, 7000) + H / 2
        cx, cy = r.uniform(0, W), r.uniform(0, H)
        d = r.uniform(0.3, 4)
        tris.append((v(fx, fy, z(r)), v(cx, cy, z(r)), v(cx + d, cy + d * r.uniform(-1, 1), z(r)), col(r)))
    return tris


def ties(r):
    # A mesh with every vertex on a pixel centre or a pixel corner: shared edges through pixel
    # centres (the tie rule decides every such pixel exactly once), plus fans through one centre.
    tris = []
    step = 8
    for j in range(0, 240, step):
        for i in range(0, 240, step):
            o = 0.5 if (i // step + j // step) % 2 else 0.0
            a, b = v(i + o, j + o, 0.5), v(i + step + o, j + o, 0.5)
            c, d = v(i + step + o, j + step + o, 0.5), v(i + o, j + step + o, 0.5)
            tris.append((a, b, c, col(r)))
            tris.append((a, c, d, col(r)))
    cx, cy = 128.5, 128.5
    for k in range(16):
        import math
        a0, a1 = 2 * math.pi * k / 16, 2 * math.pi * (k + 1) / 16
        tris.append((v(cx, cy, 0.25), v(round(cx + 60 * math.cos(a0)) + 0.5, round(cy + 60 * math.sin(a0)) + 0.5, 0.25),
                     v(round(cx + 60 * math.cos(a1)) + 0.5, round(cy + 60 * math.sin(a1)) + 0.5, 0.25), col(r)))
    return tris


def overlap(r, n=200):
    # Many triangles over the same pixels, depths in both orders and equal (the depth test, the
    # depth stage's read-after-write waits).
    tris = []
    for k in range(n):
        s = r.uniform(2, 12)
        cx, cy = 64 + r.uniform(-2, 2), 64 + r.uniform(-2, 2)
        zz = r.choice([0.5, z(r)])
        tris.append((v(cx - s, cy - s, zz), v(cx + s, cy - s, zz), v(cx, cy + s, zz), col(r)))
    return tris


def mixed(r, n=1000):
    tris = []
    for _ in range(n):
        k = r.random()
        s = 3 if k < 0.5 else 20 if k < 0.85 else 90 if k < 0.97 else 300
        cx, cy = r.uniform(-10, W + 10), r.uniform(-10, H + 10)
        tris.append(tuple(v(cx + r.uniform(-s, s), cy + r.uniform(-s, s), z(r)) for _ in range(3)) + (col(r),))
    return tris


def clusters(r):
    # 2 to 5 triangles over each cell of a 12 x 12 grid (21 pixels apart, no two cells
    # overlapping), random depths: a quad of the next triangle that read the depth buffer before
    # the previous triangle's write (a missing read-after-write wait) leaves a wrong final value.
    tris = []
    for gy in range(12):
        for gx in range(12):
            cx, cy = 11 + 21 * gx + r.uniform(-1, 1), 11 + 21 * gy + r.uniform(-1, 1)
            for _ in range(r.randint(2, 5)):
                s = r.uniform(1.5, 8)
                zz = z(r)
                j = lambda: r.uniform(-0.9, 0.9)
                tris.append((v(cx - s + j(), cy - s + j(), zz), v(cx + s + j(), cy - s + j(), zz),
                             v(cx + j(), cy + s + j(), zz), col(r)))
    return tris


CASES = {"big": big, "fullscreen": fullscreen, "tiny": tiny, "slivers": slivers,
         "needles": needles, "ties": ties, "overlap": overlap, "mixed": mixed,
         "clusters": clusters}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--long", type=int, default=0)
    a = ap.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    jobs = [(name, fn, 1000 + i) for i, (name, fn) in enumerate(CASES.items())]
    for i in range(a.long):
        jobs.append(("long-%02d" % i, lambda r: mixed(r, 2000), 5000 + i))
    for name, fn, seed in jobs:
        r = random.Random(seed)
        path = os.path.join(a.dir, name + ".txt")
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            f.write("# scripts/frame-cases.py: case %s (seed %d), window space, 256x256\n" % (name, seed))
            f.write(fmt(fn(r)))
        os.replace(tmp, path)


if __name__ == "__main__":
    main()
