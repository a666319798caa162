#!/usr/bin/python3
"""The timing model against the RTL raster pipeline (docs/timing-validation.md): runs every case
through `fxraster-cosim --frame ... --json`, prints the per-case table, the per-counter table,
the mean absolute error and Pearson r as Markdown, and draws the log-log correlation plot.

    /usr/bin/python3 scripts/timing-validation.py [--build build] [--long N] \
        [--plot docs/images/timing-validation/correlation.png] [--out out/timing-validation]

The cases are those of rtl_ref/CMakeLists.txt (FXR_FRAME_CASES, with their bounds); --long N
adds N random lists of 2000 triangles (scripts/frame-cases.py --long N, seeds 5000 + i), bound
5 %. Exit status 1 when a case mismatches a pixel or exceeds its bound. matplotlib: the Debian
/usr/bin/python3 has it (python3-matplotlib)."""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FR = "rtl_ref/tests/frames/"
LIST = ["--size", "256x256", "--window"]
T8 = LIST + ["--depth", "d32f", "--tile-levels", "8"]
F1 = LIST + ["--fifo1"]
S256 = ["--set", "framebuffer.width=256", "--set", "framebuffer.height=256"]

# name, class, input, arguments, bound (percent); the same as rtl_ref/CMakeLists.txt
CASES = [
    ("big", "micro", FR + "big.txt", LIST, 2),
    ("fullscreen", "micro", FR + "fullscreen.txt", LIST, 2),
    ("tiny", "micro", FR + "tiny.txt", LIST, 2),
    ("slivers", "micro", FR + "slivers.txt", LIST, 2),
    ("t8_big", "micro", FR + "big.txt", T8, 2),
    ("t8_fullscreen", "micro", FR + "fullscreen.txt", T8, 2),
    ("t8_tiny", "micro", FR + "tiny.txt", T8, 2),
    ("t8_slivers", "micro", FR + "slivers.txt", T8, 2),
    ("fifo1_big", "micro", FR + "big.txt", F1, 2),
    ("fifo1_fullscreen", "micro", FR + "fullscreen.txt", F1, 2),
    ("fifo1_tiny", "micro", FR + "tiny.txt", F1, 2),
    ("fifo1_slivers", "micro", FR + "slivers.txt", F1, 2),
    ("needles", "hard", FR + "needles.txt", LIST, 1),
    ("ties", "hard", FR + "ties.txt", LIST, 1),
    ("overlap", "hard", FR + "overlap.txt", LIST, 1),
    ("fifo1_overlap", "hard", FR + "overlap.txt", F1, 1),
    ("clusters", "hard", FR + "clusters.txt", LIST, 1),
    ("fifo1_clusters", "hard", FR + "clusters.txt", F1, 1),
    ("mixed", "random", FR + "mixed.txt", LIST, 5),
    ("t8_mixed", "random", FR + "mixed.txt", T8, 5),
    ("fifo1_mixed", "random", FR + "mixed.txt", F1, 5),
    ("scene_default", "scene", "scenes/default.json", S256, 5),
    ("scene_intersecting", "scene", "scenes/intersecting.json", S256, 5),
    ("scene_flat_vs_gouraud", "scene", "scenes/flat-vs-gouraud.json", S256, 5),
    ("scene_intersecting_scissor", "scene", "scenes/intersecting.json",
     S256 + ["--set", 'scissor={"x":36,"y":21,"width":151,"height":179}'], 5),
    ("t8_scene_intersecting", "scene", "scenes/intersecting.json",
     S256 + ["--set", "precision.depth_format=d32f", "--set", "precision.tile_levels=[8]"], 5),
    ("fifo1_needles", "hard", FR + "needles.txt", F1, 1),
    ("fifo1_ties", "hard", FR + "ties.txt", F1, 1),
]


def pearson(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    return sxy / math.sqrt(sxx * syy)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--long", type=int, default=0)
    ap.add_argument("--plot", default="")
    ap.add_argument("--out", default="out/timing-validation")
    ap.add_argument("--timing-set", action="append", default=[],
                    help="KEY=VALUE passed to every run (a study of the configuration)")
    ap.add_argument("--coverage-fifo-offset", type=int, default=None,
                    help="run the model with coverage.fifo = the RTL's tile FIFO + K (a study; "
                         "default: the checked-in coverage.fifo, the tile FIFO itself)")
    a = ap.parse_args()
    os.chdir(ROOT)
    os.makedirs(a.out, exist_ok=True)
    cases = list(CASES)
    if a.long:
        subprocess.run([sys.executable, "scripts/frame-cases.py", a.out + "/lists", "--long", str(a.long)],
                       check=True)
        for i in range(a.long):
            cases.append(("long-%02d" % i, "random", "%s/lists/long-%02d.txt" % (a.out, i), LIST, 5))
    cosim = os.path.join(a.build, "model", "fxraster-cosim")
    rows, bad = [], 0
    for name, cls, inp, args, bound in cases:
        js = os.path.join(a.out, name + ".json")
        extra = []
        if a.coverage_fifo_offset is not None:
            f_tile = 1 if "--fifo1" in args else 4
            extra = ["--timing-set", "coverage.fifo=%d" % (f_tile + a.coverage_fifo_offset)]
        for t in a.timing_set:
            extra += ["--timing-set", t]
        r = subprocess.run([cosim, "--frame", inp, *args, *extra, "--json", js], capture_output=True,
                           text=True)
        if r.returncode not in (0, 1) or not os.path.exists(js):
            print(r.stdout + r.stderr, file=sys.stderr)
            sys.exit("%s: fxraster-cosim exit %d" % (name, r.returncode))
        with open(js) as f:
            j = json.load(f)
        ok = j["mismatched_pixels"] == 0 and abs(j["error_pct"]) <= bound
        bad += 0 if ok else 1
        rows.append((name, cls, inp, args, bound, j, ok))

    print("| case | class | input | variant | triangles | RTL cycles | model cycles | error | bound | pixels |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, cls, inp, args, bound, j, ok in rows:
        print("| %s | %s | `%s` | %s | %d | %d | %d | %+.2f %% | %d %% | %s |" % (
            name, cls, os.path.basename(inp), j["variant"], j["triangles"], j["rtl_cycles"],
            j["model_cycles"], j["error_pct"], bound,
            "match" if j["mismatched_pixels"] == 0 else "%d MISMATCH" % j["mismatched_pixels"]))
    errs = [abs(r[5]["error_pct"]) for r in rows]
    print()
    for cls in ["micro", "hard", "random", "scene", None]:
        sel = [r for r in rows if cls is None or r[1] == cls]
        e = [abs(r[5]["error_pct"]) for r in sel]
        print("- %s: %d cases, MAE %.2f %%, max %.2f %%" % (cls or "all", len(sel), sum(e) / len(e), max(e)))
    xs = [r[5]["rtl_cycles"] for r in rows]
    ys = [r[5]["model_cycles"] for r in rows]
    print("- Pearson r (cycles): %.6f; Pearson r (log cycles): %.6f" % (
        pearson(xs, ys), pearson([math.log(x) for x in xs], [math.log(y) for y in ys])))
    print("- RTL speed: %.2f M cycles/s (all cases' cycles / their host time)" % (
        sum(xs) / sum(r[5]["rtl_seconds"] for r in rows) / 1e6))
    print()
    print("| case | block | RTL busy | model busy | RTL stalled | model stalled | RTL starved | model starved |")
    print("|---|---|---|---|---|---|---|---|")
    for name, cls, inp, args, bound, j, ok in rows:
        for b in j["blocks"]:
            print("| %s | %s | %d | %d | %d | %d | %d | %d |" % (
                name, b["name"], b["rtl"]["busy"], b["model"]["busy"], b["rtl"]["stalled"],
                b["model"]["stalled"], b["rtl"]["starved"], b["model"]["starved"]))
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 6.0))
        marks = {"micro": "o", "hard": "s", "random": "^", "scene": "D"}
        for cls, m in marks.items():
            sel = [r for r in rows if r[1] == cls]
            if sel:
                ax.scatter([r[5]["rtl_cycles"] for r in sel], [r[5]["model_cycles"] for r in sel],
                           marker=m, label=cls)
        lo, hi = min(xs + ys) / 1.5, max(xs + ys) * 1.5
        ax.plot([lo, hi], [lo, hi], "k-", lw=0.8, label="model = RTL")
        for f, s in ((1.05, "--"), (1 / 1.05, "--")):
            ax.plot([lo, hi], [lo * f, hi * f], "k" + s, lw=0.5)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_xlabel("RTL cycles (fxr_raster_top, Verilator)")
        ax.set_ylabel("timing model cycles (rtl_ref/timing/*.json)")
        ax.set_title("Timing model vs RTL, %d frames (dashed: ±5 %%)" % len(rows))
        ax.legend(loc="upper left")
        ax.grid(True, which="both", lw=0.3)
        os.makedirs(os.path.dirname(a.plot) or ".", exist_ok=True)
        tmp = a.plot + ".tmp.png"
        fig.savefig(tmp, dpi=100, bbox_inches="tight")
        os.replace(tmp, a.plot)
    if bad:
        print("%d case(s) mismatch or exceed their bound" % bad, file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
