# Stock POV-Ray (3.7, Debian) loading maps that povcodec wrote, for every scene the fixture
# rendered:
#  - legacy -> FS264 -> legacy keeps every byte of the map except the direction bytes (17-19 of
#    each record), with no trailer (a legacy map is POV-Ray's bytes); POV-Ray loads it (load_file) and
#    renders, within a small difference of the render from the original map (the directions
#    went through FS264 and back).
#  - legacy -> legacy is the original map byte for byte; with --trailer, the original map plus
#    the trailer, which POV-Ray renders pixel-identical.
#  - Control: the same render with every direction zeroed differs clearly, so the comparisons
#    above see the directions.
source "$SRC/tests/lib.sh"
: "${SCENE_MAPS:?SCENE_MAPS must name the folder of the fixture maps}"
POVRAY=${POVRAY:-povray}
PIXEL_BYTES=$((64 * 48 * 3))
# FS264 and back moves a direction by about one legacy cell at most: where photons light the
# picture it may change by a few levels, never by what wrong directions do (the zeroed control
# changes 31 to 255 levels on these scenes). Measured with 3.7.0.10: see the test's output.
MAX_ROUNDTRIP_LEVELS=8

# render_job MAP NAME OUT: renders scenes/NAME.pov from MAP (load_file) and writes the pixels
# (the last W x H x 3 bytes of the PPM: its header holds the render date) to OUT, or the reason
# to OUT.err. No user or system POV-Ray configuration is used (as in render_scenes.sh). POV-Ray
# exits non-zero when it cannot load the map. Runs as a background job: tiny renders mostly wait.
render_job() {
  local map=$1 name=$2 out=$3 stage
  stage=$(mktemp -d "$TMP/render.XXXX")
  mkdir -p "$stage/.povray/3.7"
  : >"$stage/.povray/3.7/povray.conf"
  printf '%s\n' Display=Off Verbose=Off Pause_When_Done=Off >"$stage/render.ini"
  cp "$map" "$stage/$name.ph"
  if ! (cd "$stage" && HOME="$stage" POVINI="$stage/render.ini" "$POVRAY" "+I$SRC/scenes/$name.pov" \
          "+O$name.ppm" +W64 +H48 +Q9 -A -D +FP Declare=LoadMap=1 >"$stage/log" 2>&1); then
    echo "POV-Ray could not render from $(basename "$map"): $(grep -i error "$stage/log" | head -3)" >"$out.err"
  elif ! cmp -s "$map" "$stage/$name.ph"; then
    echo "POV-Ray modified the map it loaded" >"$out.err"
  else
    tail -c "$PIXEL_BYTES" "$stage/$name.ppm" >"$out"
  fi
  rm -rf "$stage"
}

# rendered NAME OUT: the render job for OUT succeeded (a check; fails with its reason if not).
rendered() {
  checks=$((checks + 1))
  if [[ -s $2.err || ! -s $2 ]]; then
    fail "$1: $(cat "$2.err" 2>/dev/null || echo "no pixels from $(basename "$2")")"
    return 1
  fi
}

# pixel_diff A B: "DIFFERING_BYTES MAX_ABS_DIFF MEAN_ABS_DIFF" over the 8-bit channels.
pixel_diff() {
  "$PY" - "$1" "$2" <<'PYEOF'
import sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
assert len(a) == len(b), "pixel buffers differ in size"
d = [abs(x - y) for x, y in zip(a, b)]
print(sum(1 for v in d if v), max(d), "%.4f" % (sum(d) / len(d)))
PYEOF
}

# same_but_directions ORIG OUT: OUT is ORIG with only bytes 17-19 of records changed, and no
# trailer. Prints how many records' direction bytes changed.
same_but_directions() {
  "$PY" - "$1" "$2" <<'PYEOF'
import struct, sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
def fail(msg):
    print(msg); sys.exit(1)
if len(b) != len(a): fail("size %d, expected %d (no trailer)" % (len(b), len(a)))
s = struct.unpack_from("<i", a, 0)[0]
m = struct.unpack_from("<i", a, 4 + 20 * s)[0]
starts = [4 + 20 * i for i in range(s)] + [8 + 20 * s + 20 * i for i in range(m)]
if 8 + 20 * (s + m) != len(a): fail("original is not a bare POV-Ray map")
mask = bytearray(len(a))  # 1 where a byte may differ
for r in starts:
    mask[r + 17:r + 20] = b"\1\1\1"
for i, (x, y) in enumerate(zip(a, b[:len(a)])):
    if x != y and not mask[i]: fail("byte %d differs (%d -> %d), not a direction byte" % (i, x, y))
if any(b[r + 19] for r in starts): fail("padding byte 19 not written as 0")
print(sum(1 for r in starts if a[r + 17:r + 19] != b[r + 17:r + 19]), "of", len(starts))
PYEOF
}

# zero_directions IN OUT: IN with bytes 17-19 of every record set to 0 (the control).
zero_directions() {
  "$PY" - "$1" "$2" <<'PYEOF'
import struct, sys
a = bytearray(open(sys.argv[1], "rb").read())
s = struct.unpack_from("<i", a, 0)[0]
m = struct.unpack_from("<i", a, 4 + 20 * s)[0]
for r in [4 + 20 * i for i in range(s)] + [8 + 20 * s + 20 * i for i in range(m)]:
    a[r + 17:r + 20] = b"\0\0\0"
open(sys.argv[2], "wb").write(a)
PYEOF
}

scenes=()
for map in "$SCENE_MAPS"/*.ph; do
  name=$(basename "$map" .ph)
  [[ -f $SRC/scenes/$name.pov ]] && scenes+=("$name")
done
[[ ${#scenes[@]} -ge 6 ]] || fail "expected the fixture's six scene maps in $SCENE_MAPS, found ${#scenes[@]}"

# Maps to render, per scene: orig (the fixture's), back (legacy -> FS264 -> legacy), trailer
# (legacy -> legacy --trailer: the original plus povcodec's trailer) and zero (the control).
for name in "${scenes[@]}"; do
  orig=$SCENE_MAPS/$name.ph
  d=$TMP/$name
  mkdir -p "$d"
  cp "$orig" "$d/orig.ph"
  expect 0 "$POVCODEC" convert "$orig" "$d/fs264.ph" --to fs264 -q
  expect 0 "$POVCODEC" convert "$d/fs264.ph" "$d/back.ph" --to legacy -q
  checks=$((checks + 1))
  if changed=$(same_but_directions "$orig" "$d/back.ph"); then
    echo "$changed" >"$d/changed"
  else
    fail "$name: legacy -> fs264 -> legacy: $changed"
    rm -f "$d/back.ph"
  fi
  # legacy -> legacy is POV-Ray's own bytes; with --trailer, those bytes and the trailer.
  expect 0 "$POVCODEC" convert "$orig" "$d/same.ph" --to legacy -q
  checks=$((checks + 1))
  cmp -s "$orig" "$d/same.ph" || fail "$name: legacy -> legacy is not byte for byte the original"
  expect 0 "$POVCODEC" convert "$orig" "$d/trailer.ph" --to legacy --trailer -q
  checks=$((checks + 1))
  if ! cmp -s "$orig" <(head -c "$(stat -c %s "$orig")" "$d/trailer.ph") ||
     [[ $(stat -c %s "$d/trailer.ph") -ne $(($(stat -c %s "$orig") + 32)) ]]; then
    fail "$name: legacy -> legacy --trailer is not the original map plus a 32-byte trailer"
    rm -f "$d/trailer.ph"
  fi
  zero_directions "$orig" "$d/zero.ph"
done

# All renders side by side (each is about 0.9 s of mostly waiting), then the comparisons.
jobs_started=0
for name in "${scenes[@]}"; do
  for kind in orig back trailer zero; do
    [[ -f $TMP/$name/$kind.ph ]] || continue
    render_job "$TMP/$name/$kind.ph" "$name" "$TMP/$name/$kind.pix" &
    jobs_started=$((jobs_started + 1))
    if ((jobs_started % 8 == 0)); then wait; fi
  done
done
wait

for name in "${scenes[@]}"; do
  d=$TMP/$name
  rendered "$name" "$d/orig.pix" || continue

  if [[ -f $d/back.ph ]] && rendered "$name" "$d/back.pix"; then
    read -r ndiff maxdiff meandiff <<<"$(pixel_diff "$d/orig.pix" "$d/back.pix")"
    echo "$name: legacy -> fs264 -> legacy changed the direction bytes of $(cat "$d/changed") photons;" \
         "render from it: $ndiff of $PIXEL_BYTES channel bytes differ, max $maxdiff, mean $meandiff"
    checks=$((checks + 1))
    [[ $maxdiff -le $MAX_ROUNDTRIP_LEVELS ]] ||
      fail "$name: round-trip render differs by up to $maxdiff levels (limit $MAX_ROUNDTRIP_LEVELS)"
  fi

  if [[ -f $d/trailer.ph ]] && rendered "$name" "$d/trailer.pix"; then
    checks=$((checks + 1))
    if cmp -s "$d/orig.pix" "$d/trailer.pix"; then
      echo "$name: the map with povcodec's trailer renders pixel-identical"
    else
      fail "$name: the map with povcodec's trailer renders differently: $(pixel_diff "$d/orig.pix" "$d/trailer.pix")"
    fi
  fi

  if rendered "$name" "$d/zero.pix"; then
    read -r zdiff zmax zmean <<<"$(pixel_diff "$d/orig.pix" "$d/zero.pix")"
    echo "$name: control with zeroed directions: $zdiff channel bytes differ, max $zmax, mean $zmean"
    checks=$((checks + 1))
    if [[ $name == horizon ]]; then
      # Every photon of the horizon scene arrives within 0.6 degrees of the floor, inside legacy's
      # theta byte 0, which decodes to exactly horizontal: POV-Ray drops them all (issue 28), so
      # zeroing changes nothing and this scene's round trip above sees no photon light.
      [[ $zmax -eq 0 ]] ||
        fail "horizon: zeroing the directions changed pixels by $zmax levels: legacy kept some photon light"
    else
      [[ $zmax -gt $MAX_ROUNDTRIP_LEVELS ]] ||
        fail "$name: zeroing every direction changed pixels by only $zmax levels: the limit is blind"
    fi
  fi
done

finish
