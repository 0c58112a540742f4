# Maps that `povcodec convert` wrote, loaded by the patched POV-Ray: a legacy map converted to
# fs264 or tuned16 renders like the original (directions moved by at most about a legacy cell),
# and converted back from the patched POV-Ray's own fs264 map to legacy too. The hazard the
# README states is checked as well: the stock povray loads the fs264 map without complaint and
# renders it wrongly (byte 17 = 0 is every photon on the equator).
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"

# A render from a transcoded map may differ by a few levels where photons light the picture;
# wrong directions change it by far more (the stock control below, and load_roundtrip.sh's
# zeroed-direction control: 31 to 255 levels). Measured with 3.7.0.10: see the test's output.
MAX_TRANSCODE_LEVELS=8
MIN_WRONG_LEVELS=20

# load NAME MAP BINARY DIR: renders scenes/NAME.pov from MAP (load_file).
load() {
  mkdir -p "$4"
  cp "$2" "$4/$1.ph"
  povray_run "$3" "$4" "$SRC/scenes/$1.pov" Declare=LoadMap=1 || true
}

for name in mirror glass_caustic; do
  povray_run "$STOCK_POVRAY" "$TMP/$name.orig" "$SRC/scenes/$name.pov" || true
  check_rendered "$name stock shoot" "$TMP/$name.orig" || continue
  orig=$TMP/$name.orig/$name.ph
  load "$name" "$orig" "$PATCHED_POVRAY" "$TMP/$name.legacy"
  for code in fs264 tuned16; do
    expect 0 "$POVCODEC" convert "$orig" "$TMP/$name.$code.ph" --to "$code" -q
    load "$name" "$TMP/$name.$code.ph" "$PATCHED_POVRAY" "$TMP/$name.$code"
  done
  load "$name" "$TMP/$name.fs264.ph" "$STOCK_POVRAY" "$TMP/$name.fs264-stock"

  check_rendered "$name legacy load" "$TMP/$name.legacy" || continue
  same_pixels "$name: stock shoot vs patched load_file of the stock map" "$TMP/$name.orig" "$TMP/$name.legacy"
  for code in fs264 tuned16; do
    check_rendered "$name $code (converted) load" "$TMP/$name.$code" || continue
    read -r n maxdiff <<<"$(pixel_diff "$TMP/$name.legacy" "$TMP/$name.$code")"
    echo "$name: convert --to $code, loaded: $n of $PIXEL_BYTES channel bytes differ from the legacy map's render, max $maxdiff levels"
    checks=$((checks + 1))
    [[ $maxdiff -le $MAX_TRANSCODE_LEVELS ]] ||
      fail "$name: the converted $code map renders up to $maxdiff levels off (limit $MAX_TRANSCODE_LEVELS)"
  done
  if check_rendered "$name fs264 map in the stock povray" "$TMP/$name.fs264-stock"; then
    # the equator hazard: the stock povray reads fs264 codes as legacy ones
    control_render "$name: the stock povray on the fs264 map" "$TMP/$name.legacy" "$TMP/$name.fs264-stock" \
      "$MIN_WRONG_LEVELS"
  fi
done

# The patched POV-Ray's own fs264 map, converted to legacy by povcodec, loads in both.
povray_run "$PATCHED_POVRAY" "$TMP/own" "$(scene mirror fs264)" || true
if check_rendered "mirror fs264 shoot" "$TMP/own"; then
  expect 0 "$POVCODEC" convert "$TMP/own/mirror.ph" "$TMP/own.legacy.ph" --to legacy -q
  load mirror "$TMP/own.legacy.ph" "$PATCHED_POVRAY" "$TMP/own.legacy.patched"
  load mirror "$TMP/own.legacy.ph" "$STOCK_POVRAY" "$TMP/own.legacy.stock"
  check_rendered "fs264 -> legacy in the patched POV-Ray" "$TMP/own.legacy.patched" &&
    check_rendered "fs264 -> legacy in the stock povray" "$TMP/own.legacy.stock" &&
    same_pixels "mirror: fs264 -> legacy map, patched vs stock povray" "$TMP/own.legacy.patched" "$TMP/own.legacy.stock"
  read -r n maxdiff <<<"$(pixel_diff "$TMP/own" "$TMP/own.legacy.patched")"
  echo "mirror: fs264 shoot vs its legacy conversion: $n channel bytes differ, max $maxdiff levels"
  checks=$((checks + 1))
  [[ $maxdiff -le $MAX_TRANSCODE_LEVELS ]] || fail "mirror: fs264 -> legacy renders up to $maxdiff levels off"
fi

finish
