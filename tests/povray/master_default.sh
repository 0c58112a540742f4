# POV-Ray master with the upstream series (tools/povray/master/) and no direction_code in the
# scene behaves as unpatched master: for every bundled scene the same map, byte for byte, and
# the same pixels.
source "$SRC/tests/lib.sh"
source "$SRC/tools/povray/master/test_lib.sh"

names=()
for pov in "$SRC"/scenes/*.pov; do
  name=$(basename "$pov" .pov)
  names+=("$name")
  povray_run "$POVRAY_MASTER" "$TMP/$name.unpatched" "$pov" >/dev/null 2>&1 &
  povray_run "$POVRAY_MASTER_PATCHED" "$TMP/$name.patched" "$pov" >/dev/null 2>&1 &
  wait  # two renders at a time: each mostly waits
done
[[ ${#names[@]} -ge 7 ]] || fail "expected the seven bundled scenes, found ${#names[@]}"

for name in "${names[@]}"; do
  check_rendered "$name (unpatched master)" "$TMP/$name.unpatched" || continue
  check_rendered "$name (patched master)" "$TMP/$name.patched" || continue
  unpatched_map=$TMP/$name.unpatched/$name.ph patched_map=$TMP/$name.patched/$name.ph
  checks=$((checks + 1))
  if [[ ! -s $unpatched_map || ! -s $patched_map ]]; then
    fail "$name: a map is missing ($(ls "$TMP/$name.unpatched" "$TMP/$name.patched" | tr '\n' ' '))"
  elif cmp -s "$unpatched_map" "$patched_map"; then
    echo "$name: map byte-identical ($(stat -c %s "$patched_map") bytes: $(map_counts "$patched_map" | cut -d' ' -f1,2) photons)"
  else
    fail "$name: maps differ: $(cmp "$unpatched_map" "$patched_map" 2>&1 | head -n 1)"
  fi
  same_pixels "$name" "$TMP/$name.unpatched" "$TMP/$name.patched"
  # The save went through a temporary file beside the map, which is gone.
  checks=$((checks + 1))
  [[ ! -e $patched_map.tmp ]] || fail "$name: $patched_map.tmp left behind"
done

# Loading the legacy map back (load_file) renders the same pixels in both.
for bin in unpatched patched; do
  d=$TMP/mirror.load.$bin
  mkdir -p "$d"
  cp "$TMP/mirror.unpatched/mirror.ph" "$d/"
  binary=$POVRAY_MASTER
  [[ $bin == patched ]] && binary=$POVRAY_MASTER_PATCHED
  povray_run "$binary" "$d" "$SRC/scenes/mirror.pov" Declare=LoadMap=1 || true
  check_rendered "mirror load_file ($bin)" "$d"
done
same_pixels "mirror: load_file of the legacy map, unpatched vs patched" "$TMP/mirror.load.unpatched" "$TMP/mirror.load.patched"
same_pixels "mirror: load_file vs the shooting render (patched)" "$TMP/mirror.patched" "$TMP/mirror.load.patched"

finish
