# direction_code in POV-Ray master with the upstream series (tools/povray/master/), per scheme:
# the map it shoots and saves (20 bytes a photon, povcodec's trailer for fs264 and oct24), what
# povcodec reads in it (info names the scheme; on the mirror scene, stats --truth gives the
# stored directions' error near the scheme's intrinsic mean), and load_file: the render from the
# saved map is pixel-identical to the render that shot it, for surface photons (mirror) and
# media photons (media); the gathers decode with the map's scheme, whatever the scene says
# (controls below). An unknown name is a parse error that names the choices. (The series has no
# tuned16: see docs/upstream.md.)
source "$SRC/tests/lib.sh"
source "$SRC/tools/povray/master/test_lib.sh"
source "$SRC/tests/povray/lib/schemes.sh"

scheme_checks "$POVRAY_MASTER_PATCHED" \
  'Parse Error: Unknown photons direction_code "fs265": the choices are "legacy", "fs264" and "oct24"\.' \
  fs264 oct24

# A scene that asks for another direction_code than the map holds renders by the map's (a
# warning says so): the fs264 map loaded by the mirror scene with direction_code "oct24".
w=$TMP/mirror.other
mkdir -p "$w"
cp "$TMP/mirror.fs264.shoot/mirror.ph" "$w/"
povray_run "$POVRAY_MASTER_PATCHED" "$w" "$(scene mirror oct24)" Declare=LoadMap=1 || true
if check_rendered "mirror: fs264 map, scene says oct24" "$w"; then
  same_pixels "mirror: fs264 map loaded by an oct24 scene vs its fs264 shoot" "$TMP/mirror.fs264.shoot" "$w"
  flat_log "$w"
  contains 'holds direction_code "fs264", not the scene.s "oct24": using the map.s' "$w/log.flat"
fi

finish
