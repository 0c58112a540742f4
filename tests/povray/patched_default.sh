# The patched POV-Ray (tools/povray/) with no direction_code in the scene behaves as Debian's
# povray: for every bundled scene the same map, byte for byte, and the same pixels. Its version
# banner says it is patched; the stock one's does not.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"
source "$SRC/tests/povray/lib/default.sh"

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

default_checks "$STOCK_POVRAY" stock "$PATCHED_POVRAY"

finish
