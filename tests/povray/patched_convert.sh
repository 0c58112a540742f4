# Maps that `povcodec convert` wrote, loaded by the patched POV-Ray: a legacy map converted to
# fs264 or tuned16 renders like the original (directions moved by at most about a legacy cell),
# and converted back from the patched POV-Ray's own fs264 map to legacy too. The hazard the
# README states is checked as well: the stock povray loads the fs264 map without complaint and
# renders it wrongly (byte 17 = 0 is every photon on the equator).
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"
source "$SRC/tests/povray/lib/convert.sh"

convert_checks "$STOCK_POVRAY" "the stock povray" "$PATCHED_POVRAY" "the patched POV-Ray" fs264 tuned16

finish
