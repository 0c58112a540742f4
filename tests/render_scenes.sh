#!/usr/bin/env bash
# Renders every SCENES/*.pov with the real POV-Ray into OUT/NAME.ph (and OUT/NAME.png), the
# photon maps that the tests read. Usage: render_scenes.sh SCENES OUT
#
# - A map newer than its scene and than this script is kept (repeated ctest runs are quick).
# - Each scene writes its map as save_file "NAME.ph", relative to the working directory: POV-Ray
#   3.7 cannot take a string from the command line. The render runs in a staging directory and
#   the map moves into OUT only once POV-Ray has succeeded and the file is well formed, so an
#   interrupted render never leaves a half-written map that looks fresh.
# - No user or system configuration is needed: POVINI points at an ini written here (so no
#   povray.ini is read, whose Display=On would draw on the terminal), and HOME at the staging
#   directory with an empty povray.conf (so the user's I/O settings play no part). The working
#   directory is always writable under POV-Ray's own default I/O restrictions.
# - POV-Ray is $POVRAY, else `povray` (Debian package povray, 3.7).
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: render_scenes.sh SCENES_DIR OUT_DIR" >&2
  exit 2
fi
scenes=$(cd "$1" && pwd)
mkdir -p "$2"
out=$(cd "$2" && pwd)
povray=${POVRAY:-povray}
self=${BASH_SOURCE[0]}

if ! command -v "$povray" >/dev/null; then
  echo "render_scenes: $povray not found (apt-get install povray)" >&2
  exit 1
fi

shopt -s nullglob
povs=("$scenes"/*.pov)
if [[ ${#povs[@]} -eq 0 ]]; then
  echo "render_scenes: no .pov files in $scenes" >&2
  exit 1
fi

# The map layout of docs/format.md: int count, count x 20 bytes, int count, count x 20 bytes.
# Prints "SURFACE MEDIA" and fails unless the sizes add up exactly.
map_counts() {
  local size surface media
  size=$(stat -c %s "$1")
  [[ $size -ge 8 ]] || return 1
  surface=$(od -An -t d4 -N 4 "$1" | tr -d ' ')
  [[ $surface -ge 0 && $((4 + 20 * surface + 4)) -le $size ]] || return 1
  media=$(od -An -t d4 -j $((4 + 20 * surface)) -N 4 "$1" | tr -d ' ')
  [[ $media -ge 0 && $((8 + 20 * (surface + media))) -eq $size ]] || return 1
  echo "$surface $media"
}

elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { print b - a }'; }

start=$(date +%s.%N)

# render_one NAME POV: renders one scene into OUT; prints its summary line, or the reason it
# failed on stderr and returns 1.
render_one() {
  local name=$1 pov=$2 stage="$out/.render-$1" t0 t1 counts surface media
  rm -rf "$stage"
  mkdir -p "$stage/.povray/3.7"
  : >"$stage/.povray/3.7/povray.conf"
  printf '%s\n' Width=64 Height=48 Quality=9 Antialias=Off Display=Off Verbose=Off \
    Pause_When_Done=Off Output_to_File=On Output_File_Type=N >"$stage/render.ini"
  t0=$(date +%s.%N)
  if ! (cd "$stage" && HOME="$stage" POVINI="$stage/render.ini" \
          "$povray" "+I$pov" "+O$name.png" +W64 +H48 +Q9 -A -D +FN >"$out/$name.log" 2>&1); then
    echo "render_scenes: $name: POV-Ray failed; last lines of $out/$name.log:" >&2
    tail -n 20 "$out/$name.log" >&2
    rm -rf "$stage"
    return 1
  fi
  if [[ ! -s $stage/$name.ph ]]; then
    echo "render_scenes: $name: POV-Ray wrote no map $name.ph (no photons stored, or the" \
         "scene's save_file is not \"$name.ph\"); see $out/$name.log" >&2
    rm -rf "$stage"
    return 1
  fi
  if ! counts=$(map_counts "$stage/$name.ph"); then
    echo "render_scenes: $name: $name.ph is not a well-formed photon map (counts and size disagree)" >&2
    rm -rf "$stage"
    return 1
  fi
  mv -f "$stage/$name.png" "$out/$name.png" 2>/dev/null || true
  mv -f "$stage/$name.ph" "$out/$name.ph"
  rm -rf "$stage"
  t1=$(date +%s.%N)
  read -r surface media <<<"$counts"
  printf 'render_scenes: %-14s %6d surface %6d media photons  %.1f s\n' \
    "$name" "$surface" "$media" "$(elapsed "$t0" "$t1")"
}

# A tiny render spends most of its wall time waiting, not computing (about 0.9 s wall for 0.1 s
# of CPU with 3.7.0.10), so the scenes render side by side.
names=() pids=()
kept=0
for pov in "${povs[@]}"; do
  name=$(basename "$pov" .pov)
  map="$out/$name.ph"
  if [[ -f $map && $map -nt $pov && $map -nt $self ]]; then
    kept=$((kept + 1))
    continue
  fi
  render_one "$name" "$pov" >"$out/.$name.summary" 2>"$out/.$name.errors" &
  names+=("$name")
  pids+=($!)
done
failed=0 ok=0
for i in "${!names[@]}"; do
  name=${names[$i]}
  if wait "${pids[$i]}"; then
    cat "$out/.$name.summary"
    ok=$((ok + 1))
  else
    cat "$out/.$name.errors" >&2
    failed=$((failed + 1))
  fi
  rm -f "$out/.$name.summary" "$out/.$name.errors"
done
end=$(date +%s.%N)
printf 'render_scenes: %d rendered, %d failed, %d up to date, %.1f s in all\n' \
  "$ok" "$failed" "$kept" "$(elapsed "$start" "$end")"
[[ $failed -eq 0 ]]
