# direction_code in the patched POV-Ray, per scheme: the map it shoots and saves (20 bytes a
# photon, povcodec's trailer for fs264, tuned16 and oct24), what povcodec reads in it (info names the
# scheme; on the mirror scene, stats --truth gives the stored directions' error near the
# scheme's intrinsic mean), and load_file: the render from the saved map is pixel-identical to
# the render that shot it, for surface photons (mirror) and media photons (media); the gathers
# decode with the map's scheme (controls below). An unknown name is a parse error that names
# the choices.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"
source "$SRC/tests/povray/lib/schemes.sh"

scheme_checks "$PATCHED_POVRAY" \
  'Parse Error: Unknown direction_code "fs265": the choices are "legacy", "fs264", "oct24" or "tuned16"\.' \
  fs264 tuned16 oct24

finish
