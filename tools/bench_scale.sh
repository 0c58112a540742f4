#!/usr/bin/env bash
# Benchmark (not a test): issue 14's table in one command: tools/bench_convert.sh (convert,
# convert --no-sync, info against cp, cp + sync and dd) and tools/bench_stats.sh (stats against
# cp and dd) on the same SYNTHETIC maps, then every goal's met/missed line.
#
#   tools/bench_scale.sh [POVCODEC] [RUNS] [PHOTONS]   (default build/povcodec, 7, 10000000)
#
# The whole issue-14 table: tools/bench_scale.sh build/povcodec 7 10000000,100000000
# (100M photons: about 6 GB of free disk in ${TMPDIR:-/tmp} and a few minutes; not for CI).
# The maps are made once (tools/synthetic_map.py) and shared by both scripts; with
# BENCH_MAP_DIR=DIR they are kept in DIR for the next run.
set -euo pipefail
POVCODEC=${1:-build/povcodec}
RUNS=${2:-7}
PHOTONS=${3:-10000000}
DIR=$(dirname "$0")
# BENCH_MAP_DIR set: the maps are kept there (and reused when already made); else in a scratch
# folder removed at the end.
if [[ -n ${BENCH_MAP_DIR:-} ]]; then
  MAPS=$BENCH_MAP_DIR
  mkdir -p "$MAPS"
  GOALS_DIR=$(mktemp -d "${TMPDIR:-/tmp}/povcodec-bench-goals.XXXXXX")
  trap 'rm -rf "$GOALS_DIR"' EXIT
else
  MAPS=$(mktemp -d "${TMPDIR:-/tmp}/povcodec-bench-maps.XXXXXX")
  GOALS_DIR=$MAPS
  trap 'rm -rf "$MAPS"' EXIT
fi
export BENCH_MAP_DIR=$MAPS BENCH_GOALS=$GOALS_DIR/goals.txt
echo "bench_scale: $(date -u '+%F %H:%M UTC'); $(uname -srm); $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')); $(free -g | awk '/Mem:/ { print $2 " GiB" }')"
"$DIR/bench_convert.sh" "$POVCODEC" "$RUNS" "$PHOTONS"
echo
"$DIR/bench_stats.sh" "$POVCODEC" "$RUNS" "$PHOTONS"
echo
echo "bench_scale: all goals ($(date -u '+%H:%M UTC'), load $(cut -d' ' -f1-3 /proc/loadavg)):"
cat "$BENCH_GOALS"
