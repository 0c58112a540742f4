# The example regression run passes on the committed baseline, and fails (exit 1, naming the
# figure) when a baseline figure is tightened below what the code achieves. Uses the fixture's
# maps instead of rendering again; `tools/regression.sh OUT` alone renders them itself.
source "$SRC/tests/lib.sh"
export POVCODEC
expect 0 "$SRC/tools/regression.sh" --maps "$SCENE_MAPS" "$TMP/run"
contains "regression: 24 baseline figures checked, 8 maps converted: pass" "$TMP/err"

# Tighten one figure 10% below what FS264 achieves: the run must fail and say which.
awk -F, 'BEGIN { OFS = "," } $1 == "mirror" && $3 == "fresh fs264-nearest" { $4 = $4 * 0.9 } { print }' \
  "$SRC/tools/regression-baseline.csv" >"$TMP/tight.csv"
cmp -s "$TMP/tight.csv" "$SRC/tools/regression-baseline.csv" && fail "the baseline was not tightened"
expect 1 "$SRC/tools/regression.sh" --maps "$SCENE_MAPS" "$TMP/run2" "$TMP/tight.csv"
contains "fresh fs264-nearest: all bands: mean 0\.30[0-9]+ > 0\.27" "$TMP/err"
contains "regression: mirror \(original\): fresh fs264-nearest is worse than the baseline" "$TMP/err"
# A tolerance that absorbs the tightening passes again.
export TOLERANCE=0.2
expect 0 "$SRC/tools/regression.sh" --maps "$SCENE_MAPS" "$TMP/run3" "$TMP/tight.csv"
unset TOLERANCE
# An empty baseline is an error, not a pass.
printf '# nothing\n' >"$TMP/empty.csv"
expect 3 "$SRC/tools/regression.sh" --maps "$SCENE_MAPS" "$TMP/run4" "$TMP/empty.csv"
# stats --fail-above on its own: per band by default, usage errors exit 2.
expect 1 "$POVCODEC" stats "$SCENE_MAPS/mirror.ph" --truth "$SRC/scenes/mirror.truth.json" --fail-above "mean=0.302,scheme=fresh fs264-nearest"
contains "fresh fs264-nearest: band 30 .. 40: mean 0\.30[0-9]+ > 0\.302 deg" "$TMP/err"
expect 0 "$POVCODEC" stats "$SCENE_MAPS/mirror.ph" --truth "$SRC/scenes/mirror.truth.json" --fail-above "mean=0.31,max=0.55,scheme=fresh fs264-nearest"
expect_error 2 "^povcodec: --fail-above: mean needs a number" "$POVCODEC" stats "$SCENE_MAPS/mirror.ph" --fail-above "mean=x"
expect_error 2 "^povcodec: --fail-above: no comparison is named 'nope'" "$POVCODEC" stats "$SCENE_MAPS/mirror.ph" --fail-above "max=1,scheme=nope"
finish
