#!/usr/bin/env python3
"""Plots of an `fxraster sweep` from its sweep.csv alone (docs/sweep.md, "Plots").

    python3 scripts/sweep-plots.py DIR_OR_SWEEP_CSV [-o OUT_DIR] [--metric COLUMN]
    python3 scripts/sweep-plots.py DIR --host-table   # the host-cost table, from DIR/host.csv

Writes, into OUT_DIR (default: the CSV's directory):
  error_vs_cycles.png  the metric against the timing model's cycles, one panel per scene, the
                       points no other beats on both (the 2-D Pareto front) joined and marked;
  error_vs_cost.png    the same against the datapath cost proxy (cost_total_fa);
  knobs.png            one panel per axis: the metric against the axis's value at the points
                       that set that axis alone (the others at the baseline), one line per scene,
                       the baseline dashed.
Only scenes and axes with data get a panel (a figure without any is not written). z-fight pairs
(scenes "zfight ...": no colour error, no cycles) share one panel of zfight_fraction against the
cost in error_vs_cost.png (and against cycles where they have any), and knobs.png gets a
zfight_fraction panel for each axis that changes some pair's fraction (the others are named on
stdout). Rows whose status is not "ok" are left out.

--host-table prints, from DIR/host.csv alone (no plot), a Markdown table of what each knob costs
the simulation: per axis value, at the points that set that axis alone, the functional render's
(host_render_s) and the timing run's (host_timing_s) host time relative to the baseline's on the
same scene, the geometric mean over the scene files (z-fight pairs and triangle lists left out)
and the range; each time is already the minimum of host_repeats runs (docs/sweep.md).
Needs python3-matplotlib
(scripts/install-deps.sh); ctest `plots` runs it on the committed sweeps.
"""
import argparse
import csv
import math
import os
import textwrap
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
        header = list(rows[0].keys()) if rows else []
    if not rows or header[:3] != ["point", "point_hash", "scene"] or "status" not in header:
        sys.exit(f"sweep-plots: {path}: not an fxraster sweep.csv")
    axes = header[3:header.index("status")]
    return rows, axes


def num(v):
    try:
        return float(v)
    except ValueError:
        return math.nan


def short(scene):
    """A panel's title: a scene file's or triangle list's name without its extension; a z-fight
    pair's label ("zfight tilted d24 ratio=1000 z=30 d_rel=0.0001 size=64") as it is."""
    base, ext = os.path.splitext(os.path.basename(scene))
    return base if ext in (".json", ".txt") else scene


def front_2d(points):
    """Indices of the points (x, y) that no other is <= on both and < on one."""
    out = []
    for i, (x, y) in enumerate(points):
        if not any((u <= x and v <= y and (u < x or v < y)) for j, (u, v) in enumerate(points) if j != i):
            out.append(i)
    return sorted(out, key=lambda i: points[i])


ZFIGHT = "zfight_fraction"


def is_zfight(scene):
    return scene.startswith("zfight ")


def pair_label(scene):
    return short(scene)[len("zfight "):]


def wrap(title, width=34):
    return "\n".join(textwrap.wrap(title, width)) or title


def grid(n):
    cols = min(n, 4)
    return (n + cols - 1) // cols, cols


def layout(panels, path):
    """A figure of the panels present (none: no figure), each drawn by a function of its axes."""
    if not panels:
        return False
    r, c = grid(len(panels))
    fig, axs = plt.subplots(r, c, figsize=(4.2 * c, 3.6 * r), squeeze=False, layout="constrained")
    for k, draw in enumerate(panels):
        draw(axs[k // c][k % c], k == 0)
    for k in range(len(panels), r * c):
        axs[k // c][k % c].axis("off")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def series(rows, scene, xcol, ycol):
    pts = [(num(x[xcol]), num(x[ycol]), x["point"]) for x in rows if x["scene"] == scene]
    return [p for p in pts if not (math.isnan(p[0]) or math.isnan(p[1]))]


def scatter(rows, scenes, metric, xcol, xlabel, path):
    """One panel per scene with data on both columns, and one for the z-fight pairs' zfight_fraction
    where the CSV has it (each pair a colour, its front joined)."""
    panels = []

    def scene_panel(scene, pts):
        def draw(ax, first):
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=14, color="0.6", label="points")
            f = front_2d([(p[0], p[1]) for p in pts])
            ax.plot([pts[i][0] for i in f], [pts[i][1] for i in f], "o-", color="tab:red", ms=5,
                    label="Pareto front")
            base = [p for p in pts if p[2] == "0"]
            if base:
                ax.scatter([base[0][0]], [base[0][1]], marker="*", s=120, color="tab:blue",
                           label="baseline", zorder=3)
            ax.set_title(wrap(short(scene)), fontsize=10)
            ax.set_xlabel(xlabel)
            ax.set_ylabel(metric)
            ax.grid(True, alpha=0.3)
            if first:
                ax.legend(fontsize=8)
        return draw

    for scene in scenes:
        if not is_zfight(scene):
            pts = series(rows, scene, xcol, metric)
            if pts:
                panels.append(scene_panel(scene, pts))
    pairs = [(s, series(rows, s, xcol, ZFIGHT)) for s in scenes if is_zfight(s) and ZFIGHT in rows[0]]
    pairs = [(s, p) for s, p in pairs if p]
    if pairs:
        def draw_zfight(ax, first):
            for k, (scene, pts) in enumerate(pairs):
                colour = f"C{k % 10}"
                ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=12, color=colour,
                           alpha=0.5, label=pair_label(scene))
                f = front_2d([(p[0], p[1]) for p in pts])
                ax.plot([pts[i][0] for i in f], [pts[i][1] for i in f], "-", color=colour, lw=1)
            ax.set_title("z-fight pairs (each pair's front joined)", fontsize=10)
            ax.set_xlabel(xlabel)
            ax.set_ylabel(f"{ZFIGHT} (fraction of pixels)")
            ax.set_ylim(-0.05, 1.05)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=6)
        panels.append(draw_zfight)
    return layout(panels, path)


def knobs(rows, axes, scenes, metric, path):
    """One panel per axis with data: the metric of each scene that has it (each scene's baseline
    dashed); then, where the CSV has z-fight pairs, one panel per axis that changes a pair's
    zfight_fraction (the axes that change none are named on stdout)."""
    panels, unchanged = [], []

    def lines(axis, ycol, which):
        others = [a for a in axes if a != axis]
        alone = [x for x in rows if x[axis] != "" and all(x[o] == "" for o in others)]
        values = []
        for x in alone:
            if x[axis] not in values:
                values.append(x[axis])
        numeric = all(not math.isnan(num(v)) for v in values)
        if numeric:
            values.sort(key=num)
        pos = {v: (num(v) if numeric else i) for i, v in enumerate(values)}
        data = []
        for scene in which:
            pts = sorted((pos[x[axis]], num(x[ycol])) for x in alone if x["scene"] == scene)
            pts = [p for p in pts if not math.isnan(p[1])]
            base = [num(x[ycol]) for x in rows if x["point"] == "0" and x["scene"] == scene]
            base = base[0] if base and not math.isnan(base[0]) else None
            if pts:
                data.append((scene, pts, base))
        return values, numeric, data

    def panel(axis, ylabel, title, values, numeric, data, label):
        def draw(ax, first):
            for scene, pts, base in data:
                line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", ms=4,
                                label=label(scene))
                if base is not None:
                    ax.axhline(base, color=line.get_color(), ls="--", lw=0.8)
            if not numeric:
                ax.set_xticks(list(range(len(values))))
                ax.set_xticklabels(values, rotation=20, fontsize=8)
            ax.set_xlabel(axis)
            ax.set_ylabel(ylabel)
            if title:
                ax.set_title(title, fontsize=10)
            ax.grid(True, alpha=0.3)
            if first or title:
                ax.legend(fontsize=6)
        return draw

    for axis in axes:
        values, numeric, data = lines(axis, metric, [s for s in scenes if not is_zfight(s)])
        if data:
            panels.append(panel(axis, metric, "", values, numeric, data, short))
    pairs = [s for s in scenes if is_zfight(s)]
    if pairs and ZFIGHT in rows[0]:
        for axis in axes:
            values, numeric, data = lines(axis, ZFIGHT, pairs)
            if not data:
                continue
            if all(p[1] == (pts[0][1] if base is None else base) for _, pts, base in data
                   for p in pts):
                unchanged.append(axis)
                continue
            panels.append(panel(axis, f"{ZFIGHT} (fraction of pixels)", "z-fight pairs", values,
                                numeric, data, pair_label))
    if unchanged:
        print(f"sweep-plots: {ZFIGHT} of every z-fight pair unchanged by {', '.join(unchanged)} "
              "(no panel)")
    return layout(panels, path)


def host_table(directory):
    path = os.path.join(directory, "host.csv")
    rows, axes = read(path)
    for col in ("host_render_s", "host_timing_s"):
        if col not in rows[0]:
            sys.exit(f"sweep-plots: {path} has no column '{col}'")
    ok = [x for x in rows if x["status"] == "ok" and not is_zfight(x["scene"])
          and x["host_reference_s"] != ""]  # scene files only (lists have no reference time)
    base = {x["scene"]: x for x in ok if x["point"] == "0"}
    scenes = list(base)

    def ratios(sel, col):
        r = [num(x[col]) / num(base[x["scene"]][col]) for x in sel
             if num(base[x["scene"]][col]) > 0 and not math.isnan(num(x[col]))]
        if not r:
            return "—"
        g = math.exp(sum(math.log(v) for v in r) / len(r))
        return f"{g:.2f} ({min(r):.2f}–{max(r):.2f})"

    total = {c: sum(num(base[s][c]) for s in scenes) for c in ("host_render_s", "host_timing_s")}
    print(f"Host time per knob value relative to the baseline on the same scene: geometric mean "
          f"over {len(scenes)} scenes (range); from {path}. Baseline totals over the scenes: "
          f"render {total['host_render_s']:.3f} s, timing {total['host_timing_s']:.3f} s.\n")
    print("| knob | value | functional render | timing run |")
    print("|---|---|---|---|")
    for axis in axes:
        values = []
        for x in ok:
            if x["point"] != "0" and x[axis] != "" and all(x[a] == "" for a in axes if a != axis):
                if x[axis] not in values:
                    values.append(x[axis])
        for v in values:
            sel = [x for x in ok if x[axis] == v and all(x[a] == "" for a in axes if a != axis)]
            print(f"| `{axis}` | {v} | {ratios(sel, 'host_render_s')} | "
                  f"{ratios(sel, 'host_timing_s')} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("input", help="a sweep directory or its sweep.csv")
    ap.add_argument("-o", "--out", help="output directory (default: the CSV's directory)")
    ap.add_argument("--metric", default="color_mean", help="the error column (default color_mean)")
    ap.add_argument("--host-table", action="store_true",
                    help="print the per-knob host-cost table from DIR/host.csv (no plots)")
    a = ap.parse_args()
    if a.host_table:
        host_table(a.input if os.path.isdir(a.input) else os.path.dirname(a.input))
        return
    path = os.path.join(a.input, "sweep.csv") if os.path.isdir(a.input) else a.input
    rows, axes = read(path)
    if a.metric not in rows[0]:
        sys.exit(f"sweep-plots: {path} has no column '{a.metric}'")
    ok = [x for x in rows if x["status"] == "ok"]
    scenes = []
    for x in ok:
        if x["scene"] not in scenes:
            scenes.append(x["scene"])
    out = a.out or os.path.dirname(os.path.abspath(path))
    os.makedirs(out, exist_ok=True)
    written = []
    if "cycles" in rows[0] and scatter(ok, scenes, a.metric, "cycles", "cycles (timing model)",
                                       os.path.join(out, "error_vs_cycles.png")):
        written.append("error_vs_cycles.png")
    if scatter(ok, scenes, a.metric, "cost_total_fa", "datapath cost (full-adder equivalents)",
               os.path.join(out, "error_vs_cost.png")):
        written.append("error_vs_cost.png")
    if knobs(ok, axes, scenes, a.metric, os.path.join(out, "knobs.png")):
        written.append("knobs.png")
    print(f"sweep-plots: {len(ok)} rows of {path}; wrote {out}/: {' '.join(written)}")


if __name__ == "__main__":
    main()
