#!/usr/bin/env python3
"""Utilization over time of the timing model's stages, from the CSV of
`fxraster render SCENE --timing --timing-utilization FILE.csv` alone (docs/timing.md, "Traces").

    /usr/bin/python3 scripts/timing-plots.py FILE.csv [-o OUT.png] [--title TEXT]

One panel per stage (in the CSV's column order, the chain's): the fractions of each window's
cycles the stage was busy, stalled, stalled on memory (with the memory system) and starved,
stacked (the rest, up to 1, is idle); with the memory system a last panel of the memory's
bandwidth use; x is the window's first cycle. OUT.png defaults to FILE.csv with .png. Needs python3-matplotlib
(scripts/install-deps.sh; the Debian python, /usr/bin/python3).
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STATES = [("busy", "#2b8a3e"), ("stalled", "#e03131"), ("memory", "#7048e8"),
          ("starved", "#f59f00")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv")
    ap.add_argument("-o", "--out")
    ap.add_argument("--title")
    a = ap.parse_args()
    with open(a.csv, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2 or rows[0][:2] != ["first_cycle", "cycles"]:
        sys.exit(f"{a.csv}: not a --timing-utilization CSV (header first_cycle,cycles,...)")
    head, data = rows[0], rows[1:]
    stages = []
    for name in head[2:]:
        stage = name.rsplit(".", 1)[0]
        if stage not in stages and name != "memory.bandwidth":
            stages.append(stage)
    col = {name: i for i, name in enumerate(head)}
    states = [(s, c) for s, c in STATES if f"{stages[0]}.{s}" in col]
    memory = "memory.bandwidth" in col
    x = [int(r[0]) for r in data]
    width = [int(r[1]) for r in data]
    cycles = x[-1] + width[-1]
    panels = len(stages) + (1 if memory else 0)
    fig, axes = plt.subplots(panels, 1, figsize=(10, 1.1 * panels + 1.0), sharex=True,
                             squeeze=False)
    for ax, stage in zip(axes[:, 0], stages):
        ys = [[float(r[col[f"{stage}.{s}"]]) for r in data] for s, _ in states]
        ax.stackplot(x + [cycles], *[y + [y[-1]] for y in ys], step="post",
                     colors=[c for _, c in states], labels=[s for s, _ in states], linewidth=0)
        ax.set_ylim(0, 1)
        ax.set_yticks([0, 0.5, 1])
        ax.set_ylabel(stage, rotation=0, ha="right", va="center")
        ax.tick_params(labelsize=7)
        ax.set_xlim(0, cycles)
    if memory:
        ax = axes[-1, 0]
        y = [float(r[col["memory.bandwidth"]]) for r in data]
        ax.fill_between(x + [cycles], y + [y[-1]], step="post", color="#1c7ed6", linewidth=0)
        ax.set_ylim(0, 1)
        ax.set_yticks([0, 0.5, 1])
        ax.set_ylabel("memory\nbandwidth", rotation=0, ha="right", va="center")
        ax.tick_params(labelsize=7)
        ax.set_xlim(0, cycles)
    axes[0, 0].legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=4, fontsize=8,
                      frameon=False)
    axes[-1, 0].set_xlabel(f"cycle (windows of {width[0]} cycles; {cycles} cycles in all)")
    title = a.title or os.path.basename(a.csv)
    fig.suptitle(title, x=0.01, ha="left", fontsize=10)
    fig.tight_layout()
    out = a.out or os.path.splitext(a.csv)[0] + ".png"
    fig.savefig(out, dpi=100, metadata={"Software": None})
    print(f"timing-plots: wrote {out}")


if __name__ == "__main__":
    main()
