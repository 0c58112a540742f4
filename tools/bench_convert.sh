#!/usr/bin/env bash
# Benchmark (not a test): `povcodec convert` and `povcodec info` against `cp` of the same map.
#
#   tools/bench_convert.sh [POVCODEC] [RUNS] [OLD_POVCODEC]   (default build/povcodec, 11 runs)
#
# With OLD_POVCODEC (another build, e.g. of the previous commit), its convert runs in the same
# rounds as "convert-old", for a before/after measured side by side.
#
# Makes SYNTHETIC legacy maps (random locations, colours and POV-Ray-range direction codes; 90%
# surface, 10% media photons; not a kd-tree, which convert does not need) of 1 and 10 million
# photons, then times, in alternating order, several runs each of
#   cp IN OUT              plain copy (the output stays in the page cache)
#   cp IN OUT; sync OUT    copy and flush the output to disk, as convert does (it fsyncs before
#                          its atomic rename)
#   povcodec convert IN OUT --to fs264              (fsyncs OUT before the rename)
#   povcodec convert IN OUT --to fs264 --no-sync    (does not wait for the disk, like cp)
#   povcodec info IN
# The input is read once before timing, so every run reads it from the page cache. Each round
# runs every tool once, in an order rotated from round to round, so a load coming and going
# (this VM is shared) hits all of them alike. Reports the best and the median wall time of
# each, speed ratios from the best times (cp time / tool time: 1 = as fast as cp) against both
# cp and cp + sync, and peak RSS from /usr/bin/time -v (Debian package `time`).
#
# Like is compared with like. Plain cp leaves its output in the page cache for the kernel to
# write later, as convert --no-sync does; convert by default does not return before its output
# is on disk (it fsyncs before the rename that makes OUT appear whole), as cp + sync. The target
# (at least half cp's speed) is checked for both pairs. Needs /usr/bin/python3 with
# numpy (tools/synthetic_map.py), bc.
set -euo pipefail
POVCODEC=${1:-build/povcodec}
RUNS=${2:-11}
OLD=${3:-}
[[ -x $POVCODEC ]] || { echo "bench_convert: $POVCODEC is not an executable" >&2; exit 2; }
[[ -z $OLD || -x $OLD ]] || { echo "bench_convert: $OLD is not an executable" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "bench_convert: /usr/bin/time missing (apt-get install time)" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/povcodec-bench-convert.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

# synthetic_map PHOTONS FILE
synthetic_map() {
  /usr/bin/python3 "$(dirname "$0")/synthetic_map.py" "$1" "$2" 20260101
}

BENCH=bench_convert
source "$(dirname "$0")/bench_lib.sh"

echo "bench_convert: $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg); $RUNS rounds"
tools=(cp cpsync convert nosync info)
[[ -n $OLD ]] && tools+=(convert-old)
for photons in 1000000 10000000; do
  map=$WORK/synthetic-$photons.ph
  synthetic_map "$photons" "$map"
  bytes=$(stat -c %s "$map")
  cat "$map" >/dev/null  # into the page cache
  rm -f "$WORK"/*.times
  for ((run = 0; run < RUNS; ++run)); do
    # Rotate the order so that a load coming and going does not favour one tool.
    order=()
    for ((i = 0; i < ${#tools[@]}; ++i)); do order+=("${tools[(i + run) % ${#tools[@]}]}"); done
    for tool in "${order[@]}"; do
      case $tool in
        cp) measure cp cp "$map" "$WORK/out.cp" ;;
        cpsync) measure cpsync bash -c 'cp "$1" "$2" && sync "$2"' _ "$map" "$WORK/out.cp" ;;
        convert) measure convert "$POVCODEC" convert "$map" "$WORK/out.fs264" --to fs264 -q ;;
        nosync) measure nosync "$POVCODEC" convert "$map" "$WORK/out.fs264" --to fs264 -q --no-sync ;;
        info) measure info "$POVCODEC" info "$map" ;;
        convert-old) measure convert-old "$OLD" convert "$map" "$WORK/out.fs264" --to fs264 -q ;;
      esac
      rm -f "$WORK/out.cp" "$WORK/out.fs264"
    done
  done
  cp_ms=$(best "$WORK/cp.times")
  cpsync_ms=$(best "$WORK/cpsync.times")
  echo
  echo "SYNTHETIC map, $photons photons, $bytes bytes ($RUNS interleaved rounds, wall time; load now: $(cut -d' ' -f1-3 /proc/loadavg))"
  printf "  %-12s %8s %10s  %9s  %12s  %12s\n" tool "best ms" "median ms" "vs cp" "vs cp+sync" "peak RSS kB"
  for tool in "${tools[@]}"; do
    ms=$(best "$WORK/$tool.times")
    label=$tool
    [[ $tool == cpsync ]] && label="cp + sync"
    [[ $tool == nosync ]] && label="--no-sync"
    printf "  %-12s %8s %10s  %8.2fx  %11.2fx  %12s\n" "$label" "$ms" "$(median 1 "$WORK/$tool.times")" \
      "$(echo "$cp_ms / $ms" | bc -l)" "$(echo "$cpsync_ms / $ms" | bc -l)" \
      "$(peak "$WORK/$tool.times")"
  done
  # (convert's variant, what it is compared with, that one's best time)
  for pair in "nosync:cp:$cp_ms" "convert:cp + sync:$cpsync_ms"; do
    tool=${pair%%:*}
    rest=${pair#*:}
    ref=${rest#*:}
    ratio=$(echo "$ref / $(best "$WORK/$tool.times")" | bc -l)
    verdict="meets"
    (($(echo "$ratio < 0.5" | bc -l))) && verdict="misses"
    label="convert"
    [[ $tool == nosync ]] && label="convert --no-sync"
    printf "  %-17s vs %-9s %.2fx: %s the target (at least 0.50x)\n" "$label" "${rest%%:*}" "$ratio" "$verdict"
  done
done
echo
echo "vs cp: cp's best time / the tool's best (1.00x = as fast as cp; 0.50x = half cp's speed)."
