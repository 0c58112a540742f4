# Shared by tools/bench_convert.sh and tools/bench_stats.sh (sourced, not run): timing one
# command into $WORK/NAME.times and reading those files back. The sourcing script sets WORK
# (a scratch folder) and BENCH (its name, for messages).

# measure NAME CMD...: runs CMD (stdout discarded) and appends "wall_ms user_s peak_kB" to
# $WORK/NAME.times; a failing CMD ends the benchmark with its first bytes of stderr.
measure() {
  local name=$1
  shift
  # The synthetic maps' records are not in kd-tree order, which `info` reports with exit 1
  # (README, info): for info that is the expected verdict, not a failure.
  local allowed=0
  [[ $name == info ]] && allowed=1
  local t0 t1 rc=0
  t0=$(date +%s%N)
  /usr/bin/time -v -o "$WORK/time.txt" "$@" >/dev/null 2>"$WORK/stderr.txt" || rc=$?
  if ((rc > allowed)); then
    echo "$BENCH: $name failed: $(head -c 300 "$WORK/stderr.txt")" >&2
    exit 1
  fi
  t1=$(date +%s%N)
  local user rss
  user=$(awk -F: '/User time/ { gsub(/ /, "", $2); print $2 }' "$WORK/time.txt")
  rss=$(awk -F: '/Maximum resident set size/ { gsub(/ /, "", $2); print $2 }' "$WORK/time.txt")
  echo "$(((t1 - t0) / 1000000)) $user $rss" >>"$WORK/$name.times"
}

# best FILE: the smallest wall time; median COLUMN FILE; peak FILE: the largest peak RSS (kB).
best() { cut -d' ' -f1 "$1" | sort -n | head -n 1; }
median() {
  cut -d' ' -f"$1" "$2" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
peak() { cut -d' ' -f3 "$1" | sort -n | tail -n 1; }
