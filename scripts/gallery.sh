#!/usr/bin/env bash
# Render the effects gallery (docs/gallery.md) into docs/images/gallery/.
# Usage: scripts/gallery.sh [BUILD_DIR]   (default: build; needs BUILD_DIR/model/fxraster)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
fx="$build/model/fxraster"
out="$root/docs/images/gallery"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"

# shot NAME SCENE [--set KEY=VALUE ...]: render SCENE and keep its colour image as NAME.png.
shot() {
  local name="$1" scene="$2"
  shift 2
  local sets=()
  for s in "$@"; do sets+=(--set "$s"); done
  "$fx" render "$root/scenes/$scene.json" -o "$tmp/$name" "${sets[@]}" > "$tmp/$name.log"
  cp "$tmp/$name/$scene.png" "$out/$name.png"
  echo "$out/$name.png"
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
shot dynamic-env fx-dynamic-env
shot shadow-bias-0 fx-shadow 'lights[0].shadow.bias_constant=0' 'lights[0].shadow.bias_slope=0'
shot shadow-bias-default fx-shadow
shot shadow-bias-large fx-shadow 'lights[0].shadow.bias_constant=2500000' 'lights[0].shadow.bias_slope=0'
shot shadow-pcf fx-shadow 'lights[0].shadow.pcf=true' 'lights[0].shadow.size=256'
shot point-shadow fx-point-shadow
