#!/usr/bin/env bash
# Benchmark (not a test): `povcodec convert` and `povcodec info` against `cp` of the same map.
#
#   tools/bench_convert.sh [POVCODEC] [RUNS]      (default build/povcodec, 5 runs)
#
# Makes SYNTHETIC legacy maps (random locations, colours and POV-Ray-range direction codes; 90%
# surface, 10% media photons; not a kd-tree, which convert does not need) of 1 and 10 million
# photons, then times, in alternating order, several runs each of
#   cp IN OUT              plain copy (the output stays in the page cache)
#   cp IN OUT; sync OUT    copy and flush the output to disk, as convert does (it fsyncs before
#                          its atomic rename)
#   povcodec convert IN OUT --to fs264
#   povcodec info IN
# The input is read once before timing, so every run reads it from the page cache. Reports the
# median wall time of each, speed ratios (cp time / tool time: 1 = as fast as cp) and peak RSS
# from /usr/bin/time -v (Debian package `time`). Needs /usr/bin/python3 with numpy.
set -euo pipefail
POVCODEC=${1:-build/povcodec}
RUNS=${2:-5}
[[ -x $POVCODEC ]] || { echo "bench_convert: $POVCODEC is not an executable" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "bench_convert: /usr/bin/time missing (apt-get install time)" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/povcodec-bench-convert.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

# synthetic_map PHOTONS FILE
synthetic_map() {
  /usr/bin/python3 "$(dirname "$0")/synthetic_map.py" "$1" "$2" 20260101
}

# measure NAME CMD...: appends "seconds peak_kB" to $WORK/NAME.times
measure() {
  local name=$1
  shift
  local t0 t1
  t0=$(date +%s%N)
  if ! /usr/bin/time -v -o "$WORK/time.txt" "$@" >/dev/null 2>"$WORK/stderr.txt"; then
    echo "bench_convert: $name failed: $(head -c 300 "$WORK/stderr.txt")" >&2
    exit 1
  fi
  t1=$(date +%s%N)
  local rss
  rss=$(awk -F: '/Maximum resident set size/ { gsub(/ /, "", $2); print $2 }' "$WORK/time.txt")
  echo "$(((t1 - t0) / 1000000)) $rss" >>"$WORK/$name.times"
}

median() {  # median of column $1 of file $2
  cut -d' ' -f"$1" "$2" | sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
peak() { cut -d' ' -f2 "$1" | sort -n | tail -n 1; }

echo "bench_convert: $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg); $RUNS runs each"
for photons in 1000000 10000000; do
  map=$WORK/synthetic-$photons.ph
  synthetic_map "$photons" "$map"
  bytes=$(stat -c %s "$map")
  cat "$map" >/dev/null  # into the page cache
  rm -f "$WORK"/*.times
  for ((run = 0; run < RUNS; ++run)); do
    # Alternate the order so that a load coming and going does not favour one tool.
    order=(cp cpsync convert info)
    ((run % 2)) && order=(info convert cpsync cp)
    for tool in "${order[@]}"; do
      case $tool in
        cp) measure cp cp "$map" "$WORK/out.cp" ;;
        cpsync) measure cpsync bash -c 'cp "$1" "$2" && sync "$2"' _ "$map" "$WORK/out.cp" ;;
        convert) measure convert "$POVCODEC" convert "$map" "$WORK/out.fs264" --to fs264 -q ;;
        info) measure info "$POVCODEC" info "$map" ;;
      esac
      rm -f "$WORK/out.cp" "$WORK/out.fs264"
    done
  done
  cp_ms=$(median 1 "$WORK/cp.times")
  cpsync_ms=$(median 1 "$WORK/cpsync.times")
  echo
  echo "SYNTHETIC map, $photons photons, $bytes bytes (median of $RUNS runs, wall time)"
  printf "  %-22s %9s  %14s  %14s  %12s\n" tool ms "vs cp" "vs cp+sync" "peak RSS kB"
  for tool in cp cpsync convert info; do
    ms=$(median 1 "$WORK/$tool.times")
    label=$tool
    [[ $tool == cpsync ]] && label="cp + sync"
    printf "  %-22s %9s  %13.2fx  %13.2fx  %12s\n" "$label" "$ms" \
      "$(echo "$cp_ms / $ms" | bc -l)" "$(echo "$cpsync_ms / $ms" | bc -l)" \
      "$(peak "$WORK/$tool.times")"
  done
done
echo
echo "vs cp: cp's time / the tool's (1.00x = as fast as cp; 0.50x = half cp's speed)."
