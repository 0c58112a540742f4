# Maps that `povcodec convert` wrote, loaded by POV-Ray master with the upstream series
# (tools/povray/master/): a legacy map converted to fs264 or oct24 renders like the original
# (directions moved by at most about a legacy cell), tuned16 (not in the series) is refused by
# name, and patched master's own fs264 map converted back to legacy loads in unpatched and
# patched master alike. The hazard the cover letter states is checked too: unpatched master
# loads the fs264 map without complaint and renders it wrongly.
source "$SRC/tests/lib.sh"
source "$SRC/tools/povray/master/test_lib.sh"
source "$SRC/tests/povray/lib/convert.sh"

convert_checks "$POVRAY_MASTER" "unpatched master" "$POVRAY_MASTER_PATCHED" "patched master" fs264 oct24

# tuned16 (not in the series): one error that names it, no image.
for name in mirror glass_caustic; do
  expect 0 "$POVCODEC" convert "$TMP/$name.orig/$name.ph" "$TMP/$name.tuned16.ph" --to tuned16 -q
  load "$name" "$TMP/$name.tuned16.ph" "$POVRAY_MASTER_PATCHED" "$TMP/$name.tuned16"
  flat_log "$TMP/$name.tuned16"
  contains "Cannot load photon map: $name\\.ph: byte [0-9]+: direction scheme \"tuned16\"" "$TMP/$name.tuned16/log.flat"
  checks=$((checks + 1))
  [[ ! -s $TMP/$name.tuned16/image.ppm ]] || fail "$name: an image from the tuned16 map"
done

finish
