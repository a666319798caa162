#!/usr/bin/env python3
"""The depth-fighting study's figures redrawn from its CSVs (docs/depth-precision.md).

    python3 scripts/zfight-plots.py DIR [-o OUT_DIR] [--setup NAME ...]

DIR holds `fxraster zfight`'s CSVs: zfight_sweep.csv (the fighting fraction per set-up, pair,
f:n, z and d/z), zfight.csv (the measured and analytic resolution per set-up, pair, f:n and z),
zfight_analytic.csv (the analytic resolution as a curve over z; optional) and, from the full
study, zfight_masks.csv (the fighting pixels of the tilted pair at z = sqrt(f n); optional).
Writes into OUT_DIR (default DIR), for every set-up (or the --setup ones):

  heatmap_SETUP.png     one panel per pair, rows the (f:n, z) configurations grouped by f:n,
                        columns d/z on a log axis, the colour the fraction of pixels that fight
                        (colour bar), the analytic resolution d_min/z of each row marked in cyan
                        and the measured one in green, the separations not rendered grey;
  resolution_SETUP.png  the resolution d/z against z/n, log-log: the analytic curve per f:n
                        (zfight_analytic.csv; without it the analytic values of zfight.csv's
                        rows), measured points (squares tilted pair, rings facing pair) — what
                        the study's plot_SETUP.png shows;
  fightmask_SETUP.png   (with zfight_masks.csv) the fighting masks, rows f:n, columns d as a
                        multiple of the analytic resolution, pixel axes, a legend colour bar —
                        what the study's mask_SETUP.png shows.

Needs python3-matplotlib (scripts/install-deps.sh).
"""
import argparse
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap, Normalize  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402


def read(path, optional=False):
    if optional and not os.path.exists(path):
        return None
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"zfight-plots: {path}: {e.strerror}")


PALETTE = ["tab:red", "tab:orange", "tab:green", "tab:cyan", "tab:blue", "tab:purple",
           "tab:brown", "tab:pink"]


def fnum(v):
    return float(v) if v != "" else math.nan


def sup(ratio):
    """f:n as a power of ten where it is one (10^3), else as is."""
    e = math.log10(ratio)
    return f"10^{e:.0f}" if abs(e - round(e)) < 1e-9 and e >= 2 else f"{ratio:g}"


def rendered(pair, n, f, z, d):
    """Whether `fxraster zfight` renders separation d (fxr/study/zfight.cpp, run_zfight): the far
    plane (tilted: its visible part, +-6 % of its distance) stays within f, and a tilted pair's
    near edge beyond n."""
    reach = 1.06 if pair == "tilted" else 1.0
    return (z + d) * reach <= f and not (pair == "tilted" and z * 0.94 < n)


def heatmaps(setup, pairs, cells, marks, info, out):
    fig, axs = plt.subplots(1, len(pairs), figsize=(6.2 * len(pairs), 5.8), squeeze=False,
                            layout="constrained")
    image = None
    for k, pair in enumerate(pairs):
        ax = axs[0][k]
        rows = sorted(cells[(setup, pair)])
        cols = sorted({d for c in cells.values() for row in c.values() for d in row})
        grid = []
        for row in rows:
            line = []
            n, f, d_min = info.get((setup, pair) + row, (1.0, math.inf, math.nan))
            for d in cols:
                v = cells[(setup, pair)][row].get(d)
                if v is None and d_min > 0 and d > d_min and rendered(pair, n, f, row[1], d * row[1]):
                    v = 0.0  # past the measured resolution: clean (the CSV stops there)
                line.append(math.nan if v is None else v)
            grid.append(line)
        lx = [math.log10(d) for d in cols]
        half = (lx[1] - lx[0]) / 2 if len(lx) > 1 else 0.5
        cmap = plt.get_cmap("inferno").copy()
        cmap.set_bad("0.8")  # separations the study did not render (the far plane would cross f)
        image = ax.imshow(grid, aspect="auto", origin="upper", cmap=cmap,
                          norm=Normalize(0, 1), interpolation="nearest",
                          extent=(lx[0] - half, lx[-1] + half, len(rows) - 0.5, -0.5))
        for i, row in enumerate(rows):
            m = marks.get((setup, pair, row[0], row[1]))
            if not m:
                continue
            for value, colour in ((m[0], "cyan"), (m[1], "lime")):
                if value > 0:  # NaN (unresolved) fails the test
                    ax.plot([math.log10(value)] * 2, [i - 0.45, i + 0.45], color=colour, lw=1.2)
        # One tick per f:n group, at its first row.
        ticks, labels, last = [], [], None
        for i, row in enumerate(rows):
            if row[0] != last:
                ticks.append(i)
                labels.append(f"f:n {sup(row[0])}")
                last = row[0]
        ax.set_yticks(ticks)
        ax.set_yticklabels(labels)
        if k == 0:
            ax.set_ylabel("f:n, then eye distance z (within a group: near to far)")
        ax.set_xlabel("plane separation d / z (log10; d, z in eye-space units)")
        ax.set_title(f"{pair} pair")
    fig.colorbar(image, ax=axs[0].tolist(), label="fraction of pixels that fight")
    fig.suptitle(f"{setup}: fraction of pixels that fight; cyan: analytic resolution d/z, "
                 "green: measured; grey: not rendered (the far plane would cross f)", fontsize=10)
    name = f"heatmap_{setup}.png"
    fig.savefig(os.path.join(out, name), dpi=100)
    plt.close(fig)
    return name


def resolution(setup, summary, curves, out):
    rows = [r for r in summary if r["setup"] == setup]
    ratios = sorted({float(r["ratio"]) for r in rows})
    fig, ax = plt.subplots(figsize=(7.6, 5.6), layout="constrained")
    unresolved = 0
    for i, ratio in enumerate(ratios):
        colour = PALETTE[i % len(PALETTE)]
        if curves:
            pts = sorted((float(c["z_over_n"]), float(c["analytic_over_z"])) for c in curves
                         if c["setup"] == setup and float(c["ratio"]) == ratio)
        else:  # the analytic values at the study's distances only
            pts = sorted({(float(r["z_over_n"]), float(r["analytic"]) / float(r["z"])) for r in rows
                          if float(r["ratio"]) == ratio})
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "-", color=colour, lw=1.3,
                label=f"f:n {sup(ratio)}")
        for pair, marker, face in (("tilted", "s", colour), ("facing", "o", "none")):
            sel = [r for r in rows if float(r["ratio"]) == ratio and r["pair"] == pair]
            meas = [(float(r["z_over_n"]), fnum(r["d_min_over_z"])) for r in sel]
            unresolved += sum(math.isnan(m[1]) for m in meas)
            meas = [m for m in meas if not math.isnan(m[1])]
            ax.scatter([m[0] for m in meas], [m[1] for m in meas], marker=marker, s=30,
                       facecolors=face, edgecolors=colour, linewidths=1.2, zorder=3)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("eye distance z / n (log)")
    ax.set_ylabel("resolution d / z: smallest clean separation relative to z (log)")
    ax.grid(True, which="major", alpha=0.3)
    first = ax.legend(title="analytic, per f:n", fontsize=8, title_fontsize=8, loc="upper left")
    ax.add_artist(first)
    ax.legend(handles=[Line2D([], [], ls="", marker="s", color="0.3", label="measured, tilted pair"),
                       Line2D([], [], ls="", marker="o", mfc="none", color="0.3",
                              label="measured, facing pair")],
              fontsize=8, loc="lower right")
    note = f"\n({unresolved} configurations unresolved within the sweep not shown)" \
        if unresolved else ""
    ax.set_title(f"{setup}: depth resolution against distance, lines analytic, "
                 f"marks measured{note}", fontsize=10)
    name = f"resolution_{setup}.png"
    fig.savefig(os.path.join(out, name), dpi=100)
    plt.close(fig)
    return name


def mask_bits(hexstr, size):
    bits = []
    for ch in hexstr:
        v = int(ch, 16)
        bits += [(v >> (3 - b)) & 1 for b in range(4)]
    bits = bits[:size * size]
    return [bits[y * size:(y + 1) * size] for y in range(size)]  # row 0 = bottom


def fightmasks(setup, masks, out):
    rows = [m for m in masks if m["setup"] == setup]
    ratios = sorted({float(m["ratio"]) for m in rows})
    mults = sorted({float(m["d_over_analytic"]) for m in rows})
    size = int(rows[0]["size"])
    fig, axs = plt.subplots(len(ratios), len(mults), figsize=(2.3 * len(mults) + 1.6,
                            2.3 * len(ratios) + 0.9), squeeze=False, sharex=True, sharey=True,
                            layout="constrained")
    cmap = ListedColormap(["#1a40a0", "#ffd933"])
    cmap.set_bad("0.8")
    norm = BoundaryNorm([-0.5, 0.5, 1.5], 2)
    image = None
    for i, ratio in enumerate(ratios):
        for j, mult in enumerate(mults):
            ax = axs[i][j]
            m = next((m for m in rows if float(m["ratio"]) == ratio
                      and float(m["d_over_analytic"]) == mult), None)
            if m is None or m["rendered"] != "1":
                grid = [[math.nan] * size for _ in range(size)]
                ax.text(size / 2, size / 2, "not rendered\n(far plane past f)", ha="center",
                        va="center", fontsize=7)
                sub = ""
            else:
                grid = mask_bits(m["mask_hex"], size)
                sub = f"\nd/z {float(m['d_over_z']):.2g}, fighting {float(m['fight_fraction']):.2f}"
            image = ax.imshow(grid, origin="lower", cmap=cmap, norm=norm, interpolation="nearest",
                              extent=(0, size, 0, size))
            ax.set_title(f"d = {mult:g} × analytic{sub}", fontsize=8)
            if j == 0:
                z = float(m["z"]) if m else math.sqrt(ratio)
                ax.set_ylabel(f"f:n {sup(ratio)}, z = {z:.4g} n\npixel y")
            if i == len(ratios) - 1:
                ax.set_xlabel("pixel x")
    bar = fig.colorbar(image, ax=axs.ravel().tolist(), ticks=[0, 1], shrink=0.6)
    bar.ax.set_yticklabels(["near plane shows", "far plane wins\nor ties (fights)"])
    fig.suptitle(f"{setup}: fighting pixels of the tilted pair at z = sqrt(f n), both drawing "
                 f"orders, {size} × {size} pixels", fontsize=10)
    name = f"fightmask_{setup}.png"
    fig.savefig(os.path.join(out, name), dpi=100)
    plt.close(fig)
    return name


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", help="the directory of the study's CSVs (zfight_sweep.csv, zfight.csv)")
    ap.add_argument("-o", "--out", help="output directory (default: DIR)")
    ap.add_argument("--setup", action="append", help="only this set-up (repeatable)")
    a = ap.parse_args()
    sweep = read(os.path.join(a.dir, "zfight_sweep.csv"))
    summary = read(os.path.join(a.dir, "zfight.csv"))
    curves = read(os.path.join(a.dir, "zfight_analytic.csv"), optional=True)
    masks = read(os.path.join(a.dir, "zfight_masks.csv"), optional=True)
    need = {"setup", "pair", "ratio", "z", "d_over_z", "fight_fraction"}
    if not sweep or not need <= set(sweep[0]):
        sys.exit(f"zfight-plots: {a.dir}/zfight_sweep.csv: not the study's sweep CSV")
    need = {"setup", "pair", "ratio", "n", "f", "z", "z_over_n", "d_min_over_z", "analytic"}
    if not summary or not need <= set(summary[0]):
        sys.exit(f"zfight-plots: {a.dir}/zfight.csv: not the study's CSV")
    out = a.out or a.dir
    os.makedirs(out, exist_ok=True)
    # (setup, pair) -> {(ratio, z): {d/z: fraction}}
    cells = defaultdict(lambda: defaultdict(dict))
    for r in sweep:
        cells[(r["setup"], r["pair"])][(float(r["ratio"]), float(r["z"]))][float(r["d_over_z"])] = \
            float(r["fight_fraction"])
    marks, info = {}, {}
    for r in summary:
        key = (r["setup"], r["pair"], float(r["ratio"]), float(r["z"]))
        marks[key] = (float(r["analytic"]) / float(r["z"]), fnum(r["d_min_over_z"]))
        info[key] = (float(r["n"]), float(r["f"]), fnum(r["d_min_over_z"]))
    setups = sorted({s for s, _ in cells})
    if a.setup:
        missing = [s for s in a.setup if s not in setups]
        if missing:
            sys.exit(f"zfight-plots: no set-up {', '.join(missing)} in {a.dir} ({', '.join(setups)})")
        setups = a.setup
    pairs = sorted({p for _, p in cells})
    written = []
    for setup in setups:
        written.append(heatmaps(setup, pairs, cells, marks, info, out))
        written.append(resolution(setup, summary, curves, out))
        if masks and any(m["setup"] == setup for m in masks):
            written.append(fightmasks(setup, masks, out))
    print(f"zfight-plots: {len(sweep)} cells; wrote {out}/: {' '.join(written)}")


if __name__ == "__main__":
    main()
