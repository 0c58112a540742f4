# Maps that `povcodec convert` wrote, loaded by POV-Ray master with the upstream series
# (tools/povray/master/): a legacy map converted to fs264 or oct24 renders like the original
# (directions moved by at most about a legacy cell), tuned16 (not in the series) is refused:
# tuned16-v1's maps (scheme id 2, the id the series knows as povcodec's tuned16) by that name,
# today's tuned16 (id 4, after the series was written) as an unknown scheme id; and patched master's own fs264 map converted back to legacy loads in unpatched and
# patched master alike. The hazard the cover letter states is checked too: unpatched master
# loads the fs264 map without complaint and renders it wrongly.
source "$SRC/tests/lib.sh"
source "$SRC/tools/povray/master/test_lib.sh"

# A render from a transcoded map may differ by a few levels where photons light the picture;
# wrong directions change it by far more (the unpatched control below).
MAX_TRANSCODE_LEVELS=8
MIN_WRONG_LEVELS=20

# load NAME MAP BINARY DIR: renders scenes/NAME.pov from MAP (load_file).
load() {
  mkdir -p "$4"
  cp "$2" "$4/$1.ph"
  povray_run "$3" "$4" "$SRC/scenes/$1.pov" Declare=LoadMap=1 || true
}

for name in mirror glass_caustic; do
  povray_run "$POVRAY_MASTER" "$TMP/$name.orig" "$SRC/scenes/$name.pov" || true
  check_rendered "$name unpatched shoot" "$TMP/$name.orig" || continue
  orig=$TMP/$name.orig/$name.ph
  load "$name" "$orig" "$POVRAY_MASTER_PATCHED" "$TMP/$name.legacy"
  for code in fs264 oct24 tuned16 tuned16-v1; do
    expect 0 "$POVCODEC" convert "$orig" "$TMP/$name.$code.ph" --to "$code" -q
    load "$name" "$TMP/$name.$code.ph" "$POVRAY_MASTER_PATCHED" "$TMP/$name.$code"
  done
  load "$name" "$TMP/$name.fs264.ph" "$POVRAY_MASTER" "$TMP/$name.fs264-unpatched"

  check_rendered "$name legacy load" "$TMP/$name.legacy" || continue
  same_pixels "$name: unpatched shoot vs patched load_file of its map" "$TMP/$name.orig" "$TMP/$name.legacy"
  for code in fs264 oct24; do
    check_rendered "$name $code (converted) load" "$TMP/$name.$code" || continue
    read -r n maxdiff <<<"$(pixel_diff "$TMP/$name.legacy" "$TMP/$name.$code")"
    echo "$name: convert --to $code, loaded: $n of $PIXEL_BYTES channel bytes differ from the legacy map's render, max $maxdiff levels"
    checks=$((checks + 1))
    [[ $maxdiff -le $MAX_TRANSCODE_LEVELS ]] ||
      fail "$name: the converted $code map renders up to $maxdiff levels off (limit $MAX_TRANSCODE_LEVELS)"
  done
  # tuned16-v1 and tuned16: one error each, no image.
  flat_log "$TMP/$name.tuned16-v1"
  contains "Cannot load photon map: $name\\.ph: byte [0-9]+: direction scheme \"tuned16\"" "$TMP/$name.tuned16-v1/log.flat"
  flat_log "$TMP/$name.tuned16"
  contains "Cannot load photon map: $name\\.ph: byte [0-9]+: unknown direction scheme id 4" "$TMP/$name.tuned16/log.flat"
  for code in tuned16 tuned16-v1; do
    checks=$((checks + 1))
    [[ ! -s $TMP/$name.$code/image.ppm ]] || fail "$name: an image from the $code map"
  done
  if check_rendered "$name fs264 map in unpatched master" "$TMP/$name.fs264-unpatched"; then
    # the equator hazard: unpatched master reads fs264 codes as legacy ones
    control_render "$name: unpatched master on the fs264 map" "$TMP/$name.legacy" "$TMP/$name.fs264-unpatched" \
      "$MIN_WRONG_LEVELS"
  fi
done

# Patched master's own fs264 map, converted to legacy by povcodec, loads in both.
povray_run "$POVRAY_MASTER_PATCHED" "$TMP/own" "$(scene mirror fs264)" || true
if check_rendered "mirror fs264 shoot" "$TMP/own"; then
  expect 0 "$POVCODEC" convert "$TMP/own/mirror.ph" "$TMP/own.legacy.ph" --to legacy -q
  load mirror "$TMP/own.legacy.ph" "$POVRAY_MASTER_PATCHED" "$TMP/own.legacy.patched"
  load mirror "$TMP/own.legacy.ph" "$POVRAY_MASTER" "$TMP/own.legacy.unpatched"
  check_rendered "fs264 -> legacy in patched master" "$TMP/own.legacy.patched" &&
    check_rendered "fs264 -> legacy in unpatched master" "$TMP/own.legacy.unpatched" &&
    same_pixels "mirror: fs264 -> legacy map, patched vs unpatched master" "$TMP/own.legacy.patched" "$TMP/own.legacy.unpatched"
  read -r n maxdiff <<<"$(pixel_diff "$TMP/own" "$TMP/own.legacy.patched")"
  echo "mirror: fs264 shoot vs its legacy conversion: $n channel bytes differ, max $maxdiff levels"
  checks=$((checks + 1))
  [[ $maxdiff -le $MAX_TRANSCODE_LEVELS ]] || fail "mirror: fs264 -> legacy renders up to $maxdiff levels off"
fi

finish
