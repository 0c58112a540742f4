# The patched POV-Ray (tools/povray/) with no direction_code in the scene behaves as Debian's
# povray: for every bundled scene the same map, byte for byte, and the same pixels. Its version
# banner says it is patched; the stock one's does not.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"

run "$PATCHED_POVRAY" --version
contains 'Patched for povcodec' "$TMP/err"
# The banner's first line, the one scripts and package tools read, names the patch too (before
# it POV-Ray may complain of a missing user povray.conf, a line starting "povray: ").
checks=$((checks + 1))
first=$(grep -v '^povray: ' "$TMP/err" | head -n 1)
[[ $first =~ ^POV-Ray\ 3\.7\.[0-9.]+[a-z.]*,\ patched\ for\ povcodec$ ]] ||
  fail "--version's first line does not name the patch: $first"
run "$STOCK_POVRAY" --version
checks=$((checks + 1))
grep -q 'Patched for povcodec' "$TMP/err" && fail "the stock povray's banner says patched: wrong binary?"

names=()
for pov in "$SRC"/scenes/*.pov; do
  name=$(basename "$pov" .pov)
  names+=("$name")
  povray_run "$STOCK_POVRAY" "$TMP/$name.stock" "$pov" >/dev/null 2>&1 &
  povray_run "$PATCHED_POVRAY" "$TMP/$name.patched" "$pov" >/dev/null 2>&1 &
  wait  # two renders at a time: each mostly waits
done
[[ ${#names[@]} -ge 7 ]] || fail "expected the seven bundled scenes, found ${#names[@]}"

for name in "${names[@]}"; do
  check_rendered "$name (stock)" "$TMP/$name.stock" || continue
  check_rendered "$name (patched)" "$TMP/$name.patched" || continue
  stock_map=$TMP/$name.stock/$name.ph patched_map=$TMP/$name.patched/$name.ph
  checks=$((checks + 1))
  if [[ ! -s $stock_map || ! -s $patched_map ]]; then
    fail "$name: a map is missing ($(ls "$TMP/$name.stock" "$TMP/$name.patched" | tr '\n' ' '))"
  elif cmp -s "$stock_map" "$patched_map"; then
    echo "$name: map byte-identical ($(stat -c %s "$patched_map") bytes: $(map_counts "$patched_map" | cut -d' ' -f1,2) photons)"
  else
    fail "$name: maps differ: $(cmp "$stock_map" "$patched_map" 2>&1 | head -n 1)"
  fi
  same_pixels "$name" "$TMP/$name.stock" "$TMP/$name.patched"
done

finish
