# Light from just above the horizon (scenes/horizon.pov, issue 28): every floor photon arrives
# within 0.6 degrees of horizontal. tools/render_impact.sh renders the same photons with each
# scheme against the exact directions, at 160 x 120.
#  - No photon dropped: every photon whose exact direction is above the floor's horizon keeps a
#    decoded y > 0 with the horizon-safe schemes (fs264, tuned16: no code row on the equator),
#    by stats --exact ("horizon lost 0"); legacy, whose theta byte 0 decodes all of them to
#    exactly horizontal, loses every one.
#  - The render: legacy loses all of the photons' light (POV-Ray's gather drops a photon with
#    N.d below epsilon; the control, without which the next check could not fail). A horizon-
#    safe scheme's floor is not darker beyond what its elevation steps allow: the gather weighs
#    a photon at elevation e by about sin(e) / 0.1, so decoding e to its row's latitude scales it
#    by that over e; for the rows next to the equator (fs264 0.4 degrees, its cell up to 0.8;
#    tuned16 0.29, up to 0.68) no photon keeps less than 0.42 of its weight. Measured: fs264
#    -0.7%, tuned16 -28% of the photons' light, oct24 +0.06%.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"
IMAGE_DIFF=$(dirname "$POVCODEC")/tools/image_diff
export PATCHED_POVRAY POVCODEC IMAGE_DIFF

expect 0 bash "$SRC/tools/render_impact.sh" -o "$TMP/impact" -W 160 -H 120 "$SRC/scenes/horizon.pov"
d=$TMP/impact/horizon
grep -q 'noise floor' "$TMP/err" && fail "the two exact renders differ: $(grep 'noise floor' "$TMP/err")"

expect 0 "$POVCODEC" stats "$d/horizon.legacy.ph" --exact "$d/horizon.exact" --against fs264 tuned16
contains "^  surface stored legacy-edge .* horizon lost ([1-9][0-9]*) of \\1 " "$TMP/out"
contains "^  surface fresh fs264-nearest .* horizon lost 0 of [1-9][0-9]* " "$TMP/out"
contains "^  surface fresh tuned16 .* horizon lost 0 of [1-9][0-9]* " "$TMP/out"

expect 0 "$IMAGE_DIFF" --bias "$d/exact.exr" "$d/off.exr" "$d/legacy.exr" "$d/fs264.exr" \
  "$d/tuned16.exr" "$d/oct24.exr"
cp "$TMP/out" "$TMP/bias.tsv"
cat "$TMP/bias.tsv"
change() { awk -F'\t' -v img="$d/$1.exr" '$1 == img { print $3 }' "$TMP/bias.tsv"; }
lit=$(awk -F'\t' 'NR == 2 { print $2 }' "$TMP/bias.tsv")
checks=$((checks + 1))
[[ ${lit:-0} -ge 1000 ]] || fail "only ${lit:-0} pixels lit by photons: the scene does not light its floor"
checks=$((checks + 1))
awk -v c="$(change legacy)" 'BEGIN { exit !(c < -0.9) }' ||
  fail "legacy kept the floor's light ($(change legacy)): the check below would be blind"
for s in fs264 tuned16; do
  checks=$((checks + 1))
  awk -v c="$(change $s)" 'BEGIN { exit !(c > -0.58) }' ||
    fail "$s: the floor is darker than its elevation steps allow: photon light change $(change $s)"
done
finish
