# Light from just above the horizon (scenes/horizon.pov, issue 28): every floor photon arrives
# within 0.6 degrees of horizontal. tools/render_impact.sh renders the same photons with each
# scheme (and tuned16-v1, the first tuned16 table) against the exact directions, at 160 x 120.
#  - No photon dropped: stats --exact ("horizon lost") finds none of the photons whose exact
#    direction is above the floor decoded onto the horizon or below it with fs264 and tuned16;
#    legacy (theta byte 0 covers +-1.4 degrees) loses every one, tuned16-v1 (its row on the
#    equator) most of them.
#  - Not darker than the exact render beyond 2% of the photons' light (image_diff --bias; the two
#    exact renders must be identical, so the noise floor is 0), for fs264 and oct24; legacy,
#    whose photons POV-Ray's gather drops (N.d below epsilon), fails it: the control.
#  - tuned16 keeps every photon but fails that check on this scene (-21.9% measured): POV-Ray
#    weighs a photon this flat by its decoded elevation (trace.cpp's Lambert compensation
#    1 / max(N.d, 0.1) times the diffuse N.d), and the floor the camera sees holds photons at
#    0.3 to 0.59 degrees, which tuned16 decodes to its first row, 0.286 (FS264: 0.4).
#    docs/render-impact.md, the horizon scene. For tuned16 the test checks the bound its rows
#    allow: a photon decoded into row 0 (cell [0, 2a], the row at a) keeps at least half its
#    weight, one in a higher row more, so the floor keeps more than half its light.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"
IMAGE_DIFF=$(dirname "$POVCODEC")/tools/image_diff
export PATCHED_POVRAY POVCODEC IMAGE_DIFF
schemes="legacy fs264 tuned16 tuned16-v1 oct24"

expect 0 env RENDER_IMPACT_SCHEMES="$schemes" bash "$SRC/tools/render_impact.sh" -o "$TMP/impact" \
  -W 160 -H 120 "$SRC/scenes/horizon.pov"
d=$TMP/impact/horizon
grep -q 'noise floor' "$TMP/err" && fail "the two exact renders differ: $(grep 'noise floor' "$TMP/err")"

expect 0 "$POVCODEC" stats "$d/horizon.legacy.ph" --exact "$d/horizon.exact" --against fs264 tuned16
contains "^  surface stored legacy-edge .* horizon lost ([1-9][0-9]*) of \\1 " "$TMP/out"
contains "^  surface fresh fs264-nearest .* horizon lost 0 of [1-9][0-9]* " "$TMP/out"
contains "^  surface fresh tuned16 .* horizon lost 0 of [1-9][0-9]* " "$TMP/out"
expect 0 "$POVCODEC" stats "$d/horizon.legacy.ph" --exact "$d/horizon.exact" --against tuned16-v1
contains "^  surface fresh tuned16-v1 .* horizon lost [1-9][0-9]* of [1-9][0-9]* " "$TMP/out"

# shellcheck disable=SC2086  # the scheme list splits into words
expect 0 "$IMAGE_DIFF" --bias "$d/exact.exr" "$d/off.exr" $(printf "$d/%s.exr " $schemes)
cp "$TMP/out" "$TMP/bias.tsv"
cat "$TMP/bias.tsv"
change() { awk -F'\t' -v img="$d/$1.exr" '$1 == img { print $3 }' "$TMP/bias.tsv"; }
lit=$(awk -F'\t' 'NR == 2 { print $2 }' "$TMP/bias.tsv")
checks=$((checks + 1))
[[ ${lit:-0} -ge 1000 ]] || fail "only ${lit:-0} pixels lit by photons: the scene does not light its floor"
# not_darker SCHEME: its photons' light is not below the exact render's by more than 2%.
not_darker() { awk -v c="$(change "$1")" 'BEGIN { exit !(c != "" && c >= -0.02) }'; }
checks=$((checks + 1))
not_darker legacy && fail "legacy kept the floor's light ($(change legacy)): the check below would be blind"
for s in fs264 oct24; do
  checks=$((checks + 1))
  not_darker $s || fail "$s: the floor is darker than the exact render: photon light change $(change $s)"
done
checks=$((checks + 1))
awk -v c="$(change tuned16)" 'BEGIN { exit !(c != "" && c > -0.5) }' ||
  fail "tuned16: the floor is darker than its rows allow: photon light change $(change tuned16)"
finish
