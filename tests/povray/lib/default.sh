# The no-keyword check that the 3.7 series (tests/povray/patched_default.sh) and the master
# series (tests/povray/master_default.sh) share, sourced after the build's helpers (whose
# povray_run it uses).

# default_checks BASE BASE_NAME PATCHED: every bundled scene (scenes/*.pov, at least seven,
# their names in $names) rendered by BASE (called BASE_NAME) into $TMP/NAME.base and by PATCHED
# into $TMP/NAME.patched: the same map, byte for byte, and the same pixels.
default_checks() {
  local base=$1 base_name=$2 patched=$3 pov name base_map patched_map
  names=()
  for pov in "$SRC"/scenes/*.pov; do
    name=$(basename "$pov" .pov)
    names+=("$name")
    povray_run "$base" "$TMP/$name.base" "$pov" >/dev/null 2>&1 &
    povray_run "$patched" "$TMP/$name.patched" "$pov" >/dev/null 2>&1 &
    wait  # two renders at a time: each mostly waits
  done
  [[ ${#names[@]} -ge 7 ]] || fail "expected the seven bundled scenes, found ${#names[@]}"

  for name in "${names[@]}"; do
    check_rendered "$name ($base_name)" "$TMP/$name.base" || continue
    check_rendered "$name (patched)" "$TMP/$name.patched" || continue
    base_map=$TMP/$name.base/$name.ph patched_map=$TMP/$name.patched/$name.ph
    checks=$((checks + 1))
    if [[ ! -s $base_map || ! -s $patched_map ]]; then
      fail "$name: a map is missing ($(ls "$TMP/$name.base" "$TMP/$name.patched" | tr '\n' ' '))"
    elif cmp -s "$base_map" "$patched_map"; then
      echo "$name: map byte-identical ($(stat -c %s "$patched_map") bytes: $(map_counts "$patched_map" | cut -d' ' -f1,2) photons)"
    else
      fail "$name: maps differ: $(cmp "$base_map" "$patched_map" 2>&1 | head -n 1)"
    fi
    same_pixels "$name" "$TMP/$name.base" "$TMP/$name.patched"
  done
}
