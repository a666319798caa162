#!/usr/bin/env python3
"""The depth-fighting study's heatmaps redrawn from its CSVs (docs/depth-precision.md).

    python3 scripts/zfight-plots.py DIR [-o OUT_DIR]

DIR holds `fxraster zfight`'s zfight_sweep.csv (the fighting fraction per set-up, pair, f:n, z
and d/z) and zfight.csv (the measured and analytic resolution per set-up, pair, f:n and z).
Writes OUT_DIR/heatmap_SETUP.png (default OUT_DIR = DIR) for every set-up: one panel per pair,
rows the (f:n, z) configurations grouped by f:n, columns d/z on a log axis, the colour the
fraction of tiles that fight (colour bar), the analytic resolution d_min/z of each row marked
in cyan and the measured one in green, the separations the study did not render grey. Needs python3-matplotlib (scripts/install-deps.sh).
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
from matplotlib.colors import Normalize  # noqa: E402


def read(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"zfight-plots: {path}: {e.strerror}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", help="the directory of zfight_sweep.csv and zfight.csv")
    ap.add_argument("-o", "--out", help="output directory (default: DIR)")
    a = ap.parse_args()
    sweep = read(os.path.join(a.dir, "zfight_sweep.csv"))
    summary = read(os.path.join(a.dir, "zfight.csv"))
    need = {"setup", "pair", "ratio", "z", "d_over_z", "fight_fraction"}
    if not sweep or not need <= set(sweep[0]):
        sys.exit(f"zfight-plots: {a.dir}/zfight_sweep.csv: not the study's sweep CSV")
    out = a.out or a.dir
    os.makedirs(out, exist_ok=True)
    # (setup, pair) -> {(ratio, z): {d/z: fraction}}
    cells = defaultdict(lambda: defaultdict(dict))
    for r in sweep:
        cells[(r["setup"], r["pair"])][(float(r["ratio"]), float(r["z"]))][float(r["d_over_z"])] = \
            float(r["fight_fraction"])
    marks = {}
    for r in summary:
        key = (r["setup"], r["pair"], float(r["ratio"]), float(r["z"]))
        def value(col):  # empty: unresolved within the sweep's separations
            return float(r[col]) if r[col] else math.nan
        marks[key] = (value("analytic") / float(r["z"]), value("d_min_over_z"))
    setups = sorted({s for s, _ in cells})
    pairs = sorted({p for _, p in cells})
    written = []
    for setup in setups:
        fig, axs = plt.subplots(1, len(pairs), figsize=(6.2 * len(pairs), 5.8), squeeze=False,
                                layout="constrained")
        image = None
        for k, pair in enumerate(pairs):
            ax = axs[0][k]
            rows = sorted(cells[(setup, pair)])
            cols = sorted({d for row in rows for d in cells[(setup, pair)][row]})
            grid = [[cells[(setup, pair)][row].get(d, math.nan) for d in cols] for row in rows]
            lx = [math.log10(d) for d in cols]
            half = (lx[1] - lx[0]) / 2 if len(lx) > 1 else 0.5
            cmap = plt.get_cmap("inferno").copy()
            cmap.set_bad("0.8")  # separations the study did not render (past the resolution)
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
                    labels.append(f"f:n {row[0]:g}")
                    last = row[0]
            ax.set_yticks(ticks)
            ax.set_yticklabels(labels)
            if k == 0:
                ax.set_ylabel("f:n, then eye distance z (within a group: near to far)")
            ax.set_xlabel("plane separation d/z (log10)")
            ax.set_title(f"{pair} pair")
        fig.colorbar(image, ax=axs[0].tolist(), label="fraction of tiles that fight")
        fig.suptitle(f"{setup}: fraction of tiles that fight; cyan: analytic resolution d_min/z, "
                     "green: measured; grey: not rendered", fontsize=10)
        name = f"heatmap_{setup}.png"
        fig.savefig(os.path.join(out, name), dpi=100)
        plt.close(fig)
        written.append(name)
    print(f"zfight-plots: {len(sweep)} cells; wrote {out}/: {' '.join(written)}")


if __name__ == "__main__":
    main()
