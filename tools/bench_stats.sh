#!/usr/bin/env bash
# Benchmark (not a test): `povcodec stats` against `cp` of the same map.
#
#   tools/bench_stats.sh [POVCODEC] [RUNS] [PHOTONS]   (default build/povcodec, 5 runs, 10000000)
#
# Without a truth, every figure of `stats` is a function of the photon's 16-bit code, so stats
# streams the map once into a 65536-entry histogram and works from that: its time should be
# the time to read the map, far below cp's (which also writes it). The target: stats at least a
# third of cp's speed on a 10-million-photon map; the figure to look at is "vs cp".
#
# Makes a SYNTHETIC legacy map (random locations and colours, direction codes uniform over
# POV-Ray's range; 90% surface, 10% media photons), reads it once into the page cache, then
# times, in alternating order, RUNS runs each of
#   cp IN OUT
#   povcodec stats IN --format csv                   (10-degree bands, fs264 and legacy)
#   povcodec stats IN --format csv --bands rows      (226 bands)
#   povcodec stats IN --format csv --exr OUT.exr     (and a 360 x 180 error map)
#   povcodec info IN                                 (another single-pass reader, for scale)
# and reports median wall time, cp's time / the tool's ("vs cp": 1.00x = as fast as cp, higher
# is faster), user CPU time and peak RSS (from /usr/bin/time -v, Debian package `time`).
# Needs /usr/bin/python3 with numpy (python3-numpy).
set -euo pipefail
POVCODEC=${1:-build/povcodec}
RUNS=${2:-5}
PHOTONS=${3:-10000000}
[[ -x $POVCODEC ]] || { echo "bench_stats: $POVCODEC is not an executable" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "bench_stats: /usr/bin/time missing (apt-get install time)" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/povcodec-bench-stats.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

MAP=$WORK/synthetic-$PHOTONS.ph
/usr/bin/python3 "$(dirname "$0")/synthetic_map.py" "$PHOTONS" "$MAP" 20261213
cat "$MAP" >/dev/null  # into the page cache

BENCH=bench_stats
source "$(dirname "$0")/bench_lib.sh"

TOOLS=(cp stats stats_rows stats_exr info)
echo "bench_stats: $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg); $RUNS runs each"
for ((run = 0; run < RUNS; ++run)); do
  # Alternate the order so that a load coming and going does not favour one tool.
  order=("${TOOLS[@]}")
  ((run % 2)) && order=(info stats_exr stats_rows stats cp)
  for tool in "${order[@]}"; do
    case $tool in
      cp) measure cp cp "$MAP" "$WORK/out.cp" ;;
      stats) measure stats "$POVCODEC" stats "$MAP" --format csv ;;
      stats_rows) measure stats_rows "$POVCODEC" stats "$MAP" --format csv --bands rows ;;
      stats_exr) measure stats_exr "$POVCODEC" stats "$MAP" --format csv --exr "$WORK/out.exr" ;;
      info) measure info "$POVCODEC" info "$MAP" ;;
    esac
    rm -f "$WORK/out.cp" "$WORK/out.exr"
  done
done

cp_ms=$(median 1 "$WORK/cp.times")
echo
echo "SYNTHETIC map, $PHOTONS photons, $(stat -c %s "$MAP") bytes (median of $RUNS runs)"
printf "  %-28s %9s  %9s  %10s  %12s\n" tool "wall ms" "vs cp" "user s" "peak RSS kB"
for tool in "${TOOLS[@]}"; do
  ms=$(median 1 "$WORK/$tool.times")
  case $tool in
    stats) label="stats" ;;
    stats_rows) label="stats --bands rows" ;;
    stats_exr) label="stats --exr (360 x 180)" ;;
    *) label=$tool ;;
  esac
  printf "  %-28s %9s  %8.2fx  %10s  %12s\n" "$label" "$ms" "$(echo "$cp_ms / $ms" | bc -l)" \
    "$(median 2 "$WORK/$tool.times")" "$(peak "$WORK/$tool.times")"
done
echo
echo "vs cp: cp's wall time / the tool's (1.00x = as fast as cp; the target for stats is >= 0.33x)."
