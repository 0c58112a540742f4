# The checks of maps that `povcodec convert` wrote that the 3.7 series
# (tests/povray/patched_convert.sh) and the master series (tests/povray/master_convert.sh)
# share, sourced after the build's helpers (whose povray_run it uses).

# A render from a transcoded map may differ by a few levels where photons light the picture;
# wrong directions change it by far more (the control on the base binary, and
# load_roundtrip.sh's zeroed-direction control: 31 to 255 levels).
MAX_TRANSCODE_LEVELS=8
MIN_WRONG_LEVELS=20

# load NAME MAP BINARY DIR: renders scenes/NAME.pov from MAP (load_file).
load() {
  mkdir -p "$4"
  cp "$2" "$4/$1.ph"
  povray_run "$3" "$4" "$SRC/scenes/$1.pov" Declare=LoadMap=1 || true
}

# convert_checks BASE BASE_NAME PATCHED PATCHED_NAME CODE...: on the mirror and glass_caustic
# scenes, BASE (the unpatched binary, called BASE_NAME in messages) shoots a legacy map; PATCHED
# loads it pixel-identical, and loads each CODE that povcodec converted it to within
# MAX_TRANSCODE_LEVELS of it; BASE renders the fs264 conversion wrongly (the equator hazard).
# Then PATCHED's own fs264 map converted to legacy renders alike in both. The converted maps
# stay in $TMP/NAME.CODE.ph.
convert_checks() {
  local base=$1 base_name=$2 patched=$3 patched_name=$4 name orig code n maxdiff
  shift 4
  for name in mirror glass_caustic; do
    povray_run "$base" "$TMP/$name.orig" "$SRC/scenes/$name.pov" || true
    check_rendered "$name shoot by $base_name" "$TMP/$name.orig" || continue
    orig=$TMP/$name.orig/$name.ph
    load "$name" "$orig" "$patched" "$TMP/$name.legacy"
    for code in "$@"; do
      expect 0 "$POVCODEC" convert "$orig" "$TMP/$name.$code.ph" --to "$code" -q
      load "$name" "$TMP/$name.$code.ph" "$patched" "$TMP/$name.$code"
    done
    load "$name" "$TMP/$name.fs264.ph" "$base" "$TMP/$name.fs264-base"

    check_rendered "$name legacy load" "$TMP/$name.legacy" || continue
    same_pixels "$name: shoot by $base_name vs load_file by $patched_name" "$TMP/$name.orig" "$TMP/$name.legacy"
    for code in "$@"; do
      check_rendered "$name $code (converted) load" "$TMP/$name.$code" || continue
      read -r n maxdiff <<<"$(pixel_diff "$TMP/$name.legacy" "$TMP/$name.$code")"
      echo "$name: convert --to $code, loaded: $n of $PIXEL_BYTES channel bytes differ from the legacy map's render, max $maxdiff levels"
      checks=$((checks + 1))
      [[ $maxdiff -le $MAX_TRANSCODE_LEVELS ]] ||
        fail "$name: the converted $code map renders up to $maxdiff levels off (limit $MAX_TRANSCODE_LEVELS)"
    done
    if check_rendered "$name fs264 map in $base_name" "$TMP/$name.fs264-base"; then
      # the equator hazard: the base binary reads fs264 codes as legacy ones
      control_render "$name: $base_name on the fs264 map" "$TMP/$name.legacy" "$TMP/$name.fs264-base" \
        "$MIN_WRONG_LEVELS"
    fi
  done

  # The patched binary's own fs264 map, converted to legacy by povcodec, loads in both.
  povray_run "$patched" "$TMP/own" "$(scene mirror fs264)" || true
  if check_rendered "mirror fs264 shoot" "$TMP/own"; then
    expect 0 "$POVCODEC" convert "$TMP/own/mirror.ph" "$TMP/own.legacy.ph" --to legacy -q
    load mirror "$TMP/own.legacy.ph" "$patched" "$TMP/own.legacy.patched"
    load mirror "$TMP/own.legacy.ph" "$base" "$TMP/own.legacy.base"
    check_rendered "fs264 -> legacy in $patched_name" "$TMP/own.legacy.patched" &&
      check_rendered "fs264 -> legacy in $base_name" "$TMP/own.legacy.base" &&
      same_pixels "mirror: fs264 -> legacy map, $patched_name vs $base_name" "$TMP/own.legacy.patched" "$TMP/own.legacy.base"
    read -r n maxdiff <<<"$(pixel_diff "$TMP/own" "$TMP/own.legacy.patched")"
    echo "mirror: fs264 shoot vs its legacy conversion: $n channel bytes differ, max $maxdiff levels"
    checks=$((checks + 1))
    [[ $maxdiff -le $MAX_TRANSCODE_LEVELS ]] || fail "mirror: fs264 -> legacy renders up to $maxdiff levels off"
  fi
  return 0
}
