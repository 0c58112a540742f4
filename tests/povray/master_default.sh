# POV-Ray master with the upstream series (tools/povray/master/) and no direction_code in the
# scene behaves as unpatched master: for every bundled scene the same map, byte for byte, and
# the same pixels.
source "$SRC/tests/lib.sh"
source "$SRC/tools/povray/master/test_lib.sh"
source "$SRC/tests/povray/lib/default.sh"

default_checks "$POVRAY_MASTER" "unpatched master" "$POVRAY_MASTER_PATCHED"

# The save went through a temporary file beside the map, which is gone.
for name in "${names[@]}"; do
  [[ -s $TMP/$name.patched/$name.ph ]] || continue
  checks=$((checks + 1))
  [[ ! -e $TMP/$name.patched/$name.ph.tmp ]] || fail "$name: $TMP/$name.patched/$name.ph.tmp left behind"
done

# Loading the legacy map back (load_file) renders the same pixels in both.
for bin in unpatched patched; do
  d=$TMP/mirror.load.$bin
  mkdir -p "$d"
  cp "$TMP/mirror.base/mirror.ph" "$d/"
  binary=$POVRAY_MASTER
  [[ $bin == patched ]] && binary=$POVRAY_MASTER_PATCHED
  povray_run "$binary" "$d" "$SRC/scenes/mirror.pov" Declare=LoadMap=1 || true
  check_rendered "mirror load_file ($bin)" "$d"
done
same_pixels "mirror: load_file of the legacy map, unpatched vs patched" "$TMP/mirror.load.unpatched" "$TMP/mirror.load.patched"
same_pixels "mirror: load_file vs the shooting render (patched)" "$TMP/mirror.patched" "$TMP/mirror.load.patched"

finish
