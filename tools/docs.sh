#!/usr/bin/env bash
# The one recipe for the committed figure files in docs/ (run by `tools/dev.sh docs`; the test
# tests/cli/docs.sh runs its deterministic part and compares with the committed files).
#   tools/docs.sh BUILD MAPS OUT [deterministic|all]
# BUILD: the build folder (povcodec, tools/tune_ring_table); MAPS: the bundled scenes' maps as
# tests/render_scenes.sh renders them with Debian's POV-Ray (MAPS/mirror.ph); OUT: where the
# files go (docs/ to remake them). Every file, and whether it is made byte for byte:
#   stats.csv    deterministic: the same map gives the same bytes (checked by the test)
#   stats.png    from stats.csv by matplotlib (tools/stats_chart.py; bytes depend on its version)
#   render.png   deterministic for the same build and Cairo/fonts (the image does not depend on
#                the thread count)
#   tuned16.txt  deterministic (tools/tune_ring_table.cpp: no clock, random numbers or threads),
#                about 30 s of CPU
#   bench.csv    TIMING-DEPENDENT: the speed columns (encode_ns .. decode_vs_oct8) change with
#                every run and the machine's load; the accuracy columns are deterministic.
#                Remade only with `all`; say the machine and load when you commit one.
#   bench.png    from bench.csv (tools/bench_chart.py)
# `deterministic` (the default) makes stats.csv, stats.png, render.png and tuned16.txt; `all`
# adds bench.csv and bench.png; `stats.csv` prints only that file, on stdout (for the test).
set -euo pipefail
build=$1 maps=$2 out=$3 what=${4:-deterministic}
src=$(cd "$(dirname "$0")/.." && pwd)
povcodec=$build/povcodec
povcodec_abs=$(cd "$build" && pwd)/povcodec
py=/usr/bin/python3  # Debian's python, for which python3-matplotlib is installed
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"

# From the maps' folder: the CSV's path column reads mirror.ph wherever the checkout is.
stats_csv() {
  (cd "$maps" && "$povcodec_abs" stats mirror.ph --truth "$src/scenes/mirror.truth.json" --bands 5 \
    --format csv)
}

if [[ $what == stats.csv ]]; then  # the test's part: stats.csv on stdout only
  stats_csv
  exit 0
fi
stats_csv >"$tmp/stats.csv"
"$py" "$src/tools/stats_chart.py" "$tmp/stats.csv" -o "$tmp/stats.png"
"$povcodec" render "$maps/mirror.ph" --truth "$src/scenes/mirror.truth.json" \
  --receiver "$src/scenes/mirror.receiver.json" --exr "$tmp/mirror.exr" --png "$tmp/render.png" >&2
echo "docs.sh: tune_ring_table (30 s of CPU; 78 s at load 15 on 2 cores)" >&2
"$build/tools/tune_ring_table" >"$tmp/tuned16.txt"
files=(stats.csv stats.png render.png tuned16.txt)
if [[ $what == all ]]; then
  "$povcodec" bench --format csv >"$tmp/bench.csv"
  "$py" "$src/tools/bench_chart.py" "$tmp/bench.csv" -o "$tmp/bench.png"
  files+=(bench.csv bench.png)
fi
for f in "${files[@]}"; do mv "$tmp/$f" "$out/$f"; done
echo "docs.sh: made ${files[*]} in $out" >&2
