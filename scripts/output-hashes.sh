#!/usr/bin/env bash
# SHA-256 of every file the model's reference workloads write, for "a refactor or a speed-up keeps
# every output bit-identical": the effects gallery (scripts/gallery.sh's shots), the depth study
# (`fxraster zfight --quick`, with its vectors), the golden vectors (scripts/gen-vectors.sh's
# commands), the timing model on every scene with its trace views, and `fxraster raster` on
# 3000-triangle random clip-space and window-space lists, flat and with per-vertex colours
# (seeded, generated here), and on the benchmarks' two grid meshes (scripts/grid-mesh.py).
#
#   scripts/output-hashes.sh [-b BUILD_DIR] > before.sha256      # record
#   scripts/output-hashes.sh [-b BUILD_DIR] --check before.sha256  # compare; exit 1 on a change
#
# Everything is written to a temporary directory (the checkout is not touched). Host times, the
# version and temporary paths are removed before hashing (below). Needs python3 (for that filter
# and the triangle lists).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build"
check=""
while [ $# -gt 0 ]; do
  case "$1" in
    -b) build="$(cd "$2" && pwd)"; shift 2 ;;
    --check) check="$2"; shift 2 ;;
    *) echo "output-hashes: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
fx="$build/model/fxraster"
[ -x "$fx" ] || { echo "output-hashes: $fx is not an executable (build it first)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
out="$tmp/out"
mkdir -p "$out"

# The gallery's shots (the same list as scripts/gallery.sh).
shot() {
  local name="$1" scene="$2"
  shift 2
  local sets=()
  for s in "$@"; do sets+=(--set "$s"); done
  "$fx" render "$root/scenes/$scene.json" -o "$out/gallery/$name" "${sets[@]}" > /dev/null
}
shot checker-perspective fx-checker-floor
shot checker-affine fx-checker-floor precision.interpolation=affine
shot sphere-flat fx-sphere-shading 'objects[0].shading=flat'
shot sphere-gouraud fx-sphere-shading 'objects[0].shading=gouraud'
shot sphere-phong fx-sphere-shading 'objects[0].shading=phong'
shot mip-none fx-mipmap 'objects[0].material.texture.mip=none'
shot mip-trilinear fx-mipmap
shot bump-vs-displace fx-bump-displace
shot cubemap fx-cubemap
shot shadow-bias-0 fx-shadow 'lights[0].shadow.bias_constant=0' 'lights[0].shadow.bias_slope=0'
shot shadow-bias-default fx-shadow
shot shadow-bias-large fx-shadow 'lights[0].shadow.bias_constant=2500000' 'lights[0].shadow.bias_slope=0'
shot shadow-pcf fx-shadow 'lights[0].shadow.pcf=true' 'lights[0].shadow.size=256'
shot dynamic-env fx-dynamic-env
shot point-shadow fx-point-shadow
shot cubemap-seamless fx-cubemap 'materials.sky.environment_map.seamless=true' 'materials.chrome.environment_map.seamless=true'
"$fx" render "$root/scenes/default.json" -o "$out/default" --compare-reference --timing > /dev/null

# The timing model on every scene (stats.json's timing section: cycles, stages, caches, memory),
# without the memory system on one, and its three trace views on two.
for s in "$root"/scenes/*.json; do
  "$fx" render "$s" -o "$out/timing/$(basename "$s" .json)" --timing > /dev/null
done
"$fx" render "$root/scenes/fx-shadow.json" -o "$out/timing-ideal" --timing \
  --timing-set memory.enabled=false > /dev/null
for s in default fx-mipmap; do
  "$fx" render "$root/scenes/$s.json" -o "$out/timing-views/$s" --timing --timing-window 0:4000 \
    --timing-trace "$out/timing-views/$s.trace.json" --timing-pipeview "$out/timing-views/$s.kanata" \
    --timing-utilization "$out/timing-views/$s.util.csv" > /dev/null
done

# The depth study, quick form, with its vectors.
"$fx" zfight --quick -o "$out/zfight" --vectors "$out/zfight-vectors" > /dev/null

# The golden vectors, regenerated into the temporary tree.
mkdir -p "$tmp/gv"
cp -r "$root/scripts" "$tmp/gv/scripts"
(cd "$tmp/gv" && scripts/gen-vectors.sh "$fx" > /dev/null)
mv "$tmp/gv/vectors" "$out/vectors"

# Random triangle lists: clip space (some cross the near plane and the guard band) and window
# space, 3000 each, fixed seeds.
python3 - "$tmp/clip.txt" "$tmp/win.txt" "$tmp/clip-rgb.txt" "$tmp/win-rgb.txt" <<'EOF'
import random, sys
r = random.Random(20261218)
with open(sys.argv[1], "w") as f:
    for _ in range(3000):
        v = []
        for _ in range(3):
            w = r.uniform(0.5, 4.0)
            v += [r.uniform(-1.3, 1.3) * w, r.uniform(-1.3, 1.3) * w, r.uniform(-1.1, 1.0) * w, w]
        c = [r.random() for _ in range(3)]
        f.write(" ".join("%.9g" % x for x in v + c) + "\n")
r = random.Random(7)
with open(sys.argv[2], "w") as f:
    for _ in range(3000):
        cx, cy, s = r.uniform(0, 512), r.uniform(0, 384), r.choice([2, 8, 40, 200])
        v = []
        for _ in range(3):
            v += [cx + r.uniform(-s, s), cy + r.uniform(-s, s), r.random()]
        c = [r.random() for _ in range(3)]
        f.write(" ".join("%.9g" % x for x in v + c) + "\n")
# Per-vertex colours: the same constructions, r g b after each vertex (w from 0.5 to 8 in clip
# space, for perspective-correct interpolation).
r = random.Random(99)
with open(sys.argv[3], "w") as f:
    for _ in range(3000):
        v = []
        for _ in range(3):
            w = r.uniform(0.5, 8.0)
            v += [r.uniform(-1.3, 1.3) * w, r.uniform(-1.3, 1.3) * w, r.uniform(-1.1, 1.0) * w, w]
            v += [r.random() for _ in range(3)]
        f.write(" ".join("%.9g" % x for x in v) + "\n")
r = random.Random(17)
with open(sys.argv[4], "w") as f:
    for _ in range(3000):
        cx, cy, s = r.uniform(0, 512), r.uniform(0, 384), r.choice([2, 8, 40, 200])
        v = []
        for _ in range(3):
            v += [cx + r.uniform(-s, s), cy + r.uniform(-s, s), r.random()]
            v += [r.random() for _ in range(3)]
        f.write(" ".join("%.9g" % x for x in v) + "\n")
EOF
python3 "$root/scripts/grid-mesh.py" gouraud "$tmp/gouraud.txt"
python3 "$root/scripts/grid-mesh.py" flat "$tmp/flat.txt"
"$fx" raster "$tmp/clip.txt" --size 640x480 -o "$out/raster/clip" > /dev/null
"$fx" raster "$tmp/win.txt" --window --size 512x384 --depth d32f -o "$out/raster/win" > /dev/null
"$fx" raster "$tmp/win.txt" --window --size 512x384 --subpixel-bits 4 --depth d16 \
  --tie-rule all_inclusive --depth-func lequal -o "$out/raster/win-s4" > /dev/null
"$fx" raster "$tmp/clip-rgb.txt" --size 640x480 -o "$out/raster/clip-rgb" > /dev/null
"$fx" raster "$tmp/win-rgb.txt" --window --size 512x384 --subpixel-bits 4 -o "$out/raster/win-rgb" \
  > /dev/null
"$fx" raster "$tmp/gouraud.txt" --size 1024x1024 -o "$out/raster/gouraud" > /dev/null
"$fx" raster "$tmp/flat.txt" --window --size 1024x1024 -o "$out/raster/flat" > /dev/null

# Remove what is not an output of the model, then hash: in JSON, host times and rates, the version
# (git revision) and the input path of the run header (a temporary); in CSV and Markdown tables,
# the host-time columns; the study's "Total N s" line.
python3 - "$out" <<'EOF'
import json, os, re, sys
DROP = ("host", "fxraster", "model_version", "git", "input", "command")
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items()
                if k not in DROP and not k.endswith("_s") and not k.endswith("per_s")}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
def host_col(name):
    return "host" in name or "per render" in name
def filter_csv(lines):
    keep, out = None, []
    for line in lines:
        cells = line.rstrip("\n").split(",")
        if keep is None:
            keep = [i for i, c in enumerate(cells) if not host_col(c)]
        out.append(",".join(cells[i] for i in keep if i < len(cells)) + "\n")
    return out
def filter_md(lines):
    keep, out = None, []
    for line in lines:
        if re.match(r"^Total [0-9.]+ s", line):
            continue
        if not line.startswith("|"):
            keep = None
            out.append(line)
            continue
        cells = line.rstrip("\n").strip("|").split("|")
        if keep is None:
            keep = [i for i, c in enumerate(cells) if not host_col(c.strip())]
        out.append("|" + "|".join(cells[i] for i in keep if i < len(cells)) + "|\n")
    return out
for d, _, files in os.walk(sys.argv[1]):
    for n in files:
        p = os.path.join(d, n)
        if n.endswith(".json"):
            with open(p) as f:
                j = json.load(f)
            with open(p, "w") as f:
                json.dump(strip(j), f, indent=1)
        elif n.endswith(".csv") or n.endswith(".md"):
            with open(p, encoding="utf-8") as f:
                lines = f.readlines()
            lines = filter_csv(lines) if n.endswith(".csv") else filter_md(lines)
            with open(p, "w", encoding="utf-8") as f:
                f.writelines(lines)
EOF
(cd "$out" && find . -type f | LC_ALL=C sort | xargs sha256sum) > "$tmp/hashes"
if [ -n "$check" ]; then
  if diff "$check" "$tmp/hashes" > "$tmp/diff"; then
    echo "output-hashes: $(wc -l < "$tmp/hashes") files, all identical to $check"
  else
    echo "output-hashes: outputs differ from $check:" >&2
    cat "$tmp/diff" >&2
    exit 1
  fi
else
  cat "$tmp/hashes"
fi
