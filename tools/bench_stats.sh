#!/usr/bin/env bash
# Benchmark (not a test): `povcodec stats` against `cp` of the same map.
#
#   tools/bench_stats.sh [POVCODEC] [RUNS] [PHOTONS]   (default build/povcodec, 7 rounds, 10000000)
#
# PHOTONS: the map sizes, comma-separated (100000000 needs about 4 GB of free disk in
# ${TMPDIR:-/tmp}; not for CI).
#
# Without a truth, every figure of `stats` is a function of the photon's 16-bit code, so stats
# streams the map once into a 65536-entry histogram and works from that: its time should be
# the time to read the map, below cp's (which also writes it). The goal (issue 14): stats at
# least 1.0x cp, peak RSS at most 64 MiB.
#
# Makes a SYNTHETIC legacy map (tools/synthetic_map.py: random locations and colours, direction
# codes uniform over POV-Ray's range; 90% surface, 10% media photons), reads it once into the
# page cache, then times, in an order rotated from round to round, RUNS rounds of
#   cp IN OUT
#   dd IN /dev/null                                  (read(2) alone, 320 KiB at a time: the
#                                                     bound of any one pass over the map)
#   povcodec stats IN --format csv                   (10-degree bands, fs264 and legacy)
#   povcodec stats IN --format csv --bands rows      (226 bands)
#   povcodec stats IN --format csv --exr OUT.exr     (and a 360 x 180 error map)
# and reports median wall time, cp's median / the tool's ("vs cp": 1.00x = as fast as cp,
# higher is faster), the same against dd's read, user CPU time and peak RSS (from
# /usr/bin/time -v, Debian package `time`), then the goals' met/missed lines.
# Needs /usr/bin/python3 with numpy (python3-numpy), bc.
set -euo pipefail
POVCODEC=${1:-build/povcodec}
RUNS=${2:-7}
PHOTONS=${3:-10000000}
[[ -x $POVCODEC ]] || { echo "bench_stats: $POVCODEC is not an executable" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "bench_stats: /usr/bin/time missing (apt-get install time)" >&2; exit 2; }
[[ $PHOTONS =~ ^[0-9]+(,[0-9]+)*$ ]] || { echo "bench_stats: PHOTONS is a comma-separated list of counts, not '$PHOTONS'" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/povcodec-bench-stats.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

BENCH=bench_stats
source "$(dirname "$0")/bench_lib.sh"

TOOLS=(cp ddread stats stats_rows stats_exr)
echo "bench_stats: $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg); $RUNS rounds"
IFS=, read -ra sizes <<<"$PHOTONS"
for photons in "${sizes[@]}"; do
  MAP=$(bench_map "$photons")
  for ((run = 0; run < RUNS; ++run)); do
    for tool in $(rotation "$run" "${TOOLS[@]}"); do
      case $tool in
        cp) measure cp cp "$MAP" "$WORK/out.cp" ;;
        ddread) measure ddread dd if="$MAP" of=/dev/null bs=327680 status=none ;;
        stats) measure stats "$POVCODEC" stats "$MAP" --format csv ;;
        stats_rows) measure stats_rows "$POVCODEC" stats "$MAP" --format csv --bands rows ;;
        stats_exr) measure stats_exr "$POVCODEC" stats "$MAP" --format csv --exr "$WORK/out.exr" ;;
      esac
      rm -f "$WORK/out.cp" "$WORK/out.exr"
    done
  done

  cp_ms=$(median 1 "$WORK/cp.times")
  read_ms=$(median 1 "$WORK/ddread.times")
  echo
  echo "SYNTHETIC map, $photons photons, $(stat -c %s "$MAP") bytes (median of $RUNS rounds; load now: $(cut -d' ' -f1-3 /proc/loadavg))"
  printf "  %-28s %9s  %9s  %9s  %10s  %12s\n" tool "wall ms" "vs cp" "vs read" "user s" "peak RSS kB"
  for tool in "${TOOLS[@]}"; do
    ms=$(median 1 "$WORK/$tool.times")
    case $tool in
      ddread) label="dd > /dev/null" ;;
      stats_rows) label="stats --bands rows" ;;
      stats_exr) label="stats --exr (360 x 180)" ;;
      *) label=$tool ;;
    esac
    printf "  %-28s %9s  %8sx  %8sx  %10s  %12s\n" "$label" "$ms" "$(ratio "$cp_ms" "$ms")" \
      "$(ratio "$read_ms" "$ms")" "$(median 2 "$WORK/$tool.times")" "$(peak "$WORK/$tool.times")"
  done
  n=$(printf "%'d" "$photons" 2>/dev/null || echo "$photons")
  goal "$n photons: stats vs cp" "$(ratio "$cp_ms" "$(median 1 "$WORK/stats.times")")" 1.0
  rss_goal "$n photons: stats" "$(peak "$WORK/stats.times")"
done
echo
echo "vs cp: cp's median time / the tool's (1.00x = as fast as cp); vs read: the same against dd's read alone."
print_goals
