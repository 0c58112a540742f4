#!/usr/bin/env bash
# An example regression run: the way to gate a POV-Ray build or a scene library on photon
# direction precision, with nothing but exit codes.
#
#   tools/regression.sh OUT [BASELINE]        render scenes/ with POV-Ray into OUT/maps, then gate
#   tools/regression.sh --maps DIR OUT [BASELINE]   use maps already rendered into DIR
#   tools/regression.sh --write-baseline DIR  print a baseline from the maps in DIR
#
# Steps: convert every map to FS264 (a batch: one bad map fails the run with exit 3); check with
# `compare` that each conversion keeps the photons and moves no direction by more than the two
# schemes' worst cases together; then for each baseline row (scene, map, comparison, mean, max)
# run `stats --truth scenes/SCENE.truth.json --fail-above ...,scope=all` with the baseline's
# overall figures plus TOLERANCE (relative, default 0.02). Exit 0 when everything holds, 1 on a
# regression.
# POVCODEC names the binary (default build/povcodec).
set -euo pipefail
cd "$(dirname "$0")/.."
povcodec=${POVCODEC:-build/povcodec}
tolerance=${TOLERANCE:-0.02}

if [[ ${1:-} == --write-baseline ]]; then
  maps=$2
  # The converted maps live only as long as this run (removed on exit, Ctrl-C included).
  scratch=$(mktemp -d "${TMPDIR:-/tmp}/povcodec-baseline.XXXXXX")
  trap 'rm -rf "$scratch"' EXIT
  echo "# scene,map,comparison,mean_deg,max_deg  (tools/regression.sh --write-baseline $maps)"
  for truth in scenes/*.truth.json; do
    scene=$(basename "$truth" .truth.json)
    for which in original converted; do
      map=$maps/$scene.ph
      if [[ $which == converted ]]; then
        map=$scratch/$scene.fs264.ph
        "$povcodec" convert "$maps/$scene.ph" "$map" --to fs264 -q
      fi
      "$povcodec" stats "$map" --truth "$truth" --format json |
        /usr/bin/python3 -c '
import json, sys
scene, which = sys.argv[1:3]
for c in json.load(sys.stdin)["summary"]["comparisons"]:
    # The converted map: only its own stored codes are new figures.
    if which == "converted" and c["label"] != "stored fs264-nearest":
        continue
    print("%s,%s,%s,%.6f,%.6f" % (scene, which, c["label"], c["mean_deg"], c["max_deg"]))' "$scene" "$which"
    done
  done
  exit 0
fi

maps=
if [[ ${1:-} == --maps ]]; then
  maps=$2
  shift 2
fi
out=${1:?usage: tools/regression.sh [--maps DIR] OUT [BASELINE]}
baseline=${2:-tools/regression-baseline.csv}
mkdir -p "$out"
if [[ -z $maps ]]; then
  bash tests/render_scenes.sh scenes "$out/maps" >&2
  maps=$out/maps
fi

status=0
mkdir -p "$out/fs264"
"$povcodec" convert "$maps"/*.ph -o "$out/fs264" --to fs264 -q || exit 3
for map in "$maps"/*.ph; do
  name=$(basename "$map")
  # compare's default tolerance: the two schemes' exact worst cases together, the furthest a
  # conversion can move a direction.
  if ! "$povcodec" compare "$map" "$out/fs264/$name" >/dev/null; then
    echo "regression: $name: conversion changed more than directions, or moved one too far" >&2
    status=1
  fi
done

rows=0
while IFS=, read -r scene which comparison mean max; do
  [[ -z $scene || $scene == \#* ]] && continue
  map=$maps/$scene.ph
  [[ $which == converted ]] && map=$out/fs264/$scene.ph
  limit_mean=$(awk -v v="$mean" -v t="$tolerance" 'BEGIN { printf "%.6f", v * (1 + t) }')
  limit_max=$(awk -v v="$max" -v t="$tolerance" 'BEGIN { printf "%.6f", v * (1 + t) }')
  rows=$((rows + 1))
  if ! "$povcodec" stats "$map" --truth "scenes/$scene.truth.json" >/dev/null \
      --fail-above "mean=$limit_mean,max=$limit_max,scheme=$comparison,scope=all"; then
    echo "regression: $scene ($which): $comparison is worse than the baseline $mean / $max deg + $tolerance" >&2
    status=1
  fi
done <"$baseline"
if [[ $rows -eq 0 ]]; then
  echo "regression: $baseline has no rows" >&2
  exit 3
fi
echo "regression: $rows baseline figures checked, $(ls "$maps"/*.ph | wc -l) maps converted: $([[ $status -eq 0 ]] && echo pass || echo FAIL)" >&2
exit $status
