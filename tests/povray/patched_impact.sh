# load_exact (patch 0005) and tools/render_impact.sh on the mirror scene at 64 x 48, 3000 photons:
#  - the script runs: same photons in all four maps, the two exact renders identical, a table
#    row per scheme;
#  - the exact render is a reference that can tell the schemes apart: legacy (about 1 degree of
#    direction error) is off by more than oct24 (about 0.01 degree), and legacy is not 0;
#  - load_exact refuses another map's exact file with one error naming it, and without
#    load_file is a parse error.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"
IMAGE_DIFF=$(dirname "$POVCODEC")/tools/image_diff
export PATCHED_POVRAY POVCODEC IMAGE_DIFF

expect 0 bash "$SRC/tools/render_impact.sh" -o "$TMP/impact" -W 64 -H 48 -c 3000 "$SRC/scenes/mirror.pov"
cp "$TMP/out" "$TMP/table.md"
[[ $(grep -c '^| mirror | ' "$TMP/table.md") -eq 4 ]] || fail "not four scheme rows: $(cat "$TMP/table.md")"
grep -q 'noise floor' "$TMP/err" && fail "the two exact renders differ: $(grep 'noise floor' "$TMP/err")"
t=$TMP/impact/mirror/table.tsv
rmse() { awk -F'\t' -v s="$1.exr" '$1 == s { print $5 }' "$t"; }
checks=$((checks + 1))
if ! awk -v l="$(rmse legacy)" -v o="$(rmse oct24)" 'BEGIN { exit !(l > 0 && o < l) }'; then
  fail "legacy RMSE $(rmse legacy) should be > 0 and above oct24's $(rmse oct24): $(cat "$t")"
fi

# Another map's exact file: a second shoot with other photons.
d=$TMP/other
povray_run "$PATCHED_POVRAY" "$d" "$(scene mirror "" '#declare PhotonCount = 2000; #declare ExactFile = "other.exact";')" ||
  fail "the second shoot failed: $(tail -n 3 "$d/log")"
cp "$TMP/impact/mirror/mirror.legacy.ph" "$d/mirror.ph"
checks=$((checks + 1))
if povray_run "$PATCHED_POVRAY" "$d" "$(scene mirror "" '#declare LoadMap = 1; #declare LoadExact = "other.exact";')"; then
  fail "load_exact accepted another map's exact file"
else
  flat_log "$d"  # POV-Ray wraps its messages at 80 columns
  if [[ $(grep -o 'Cannot use load_exact: other.exact: ' "$d/log.flat" | wc -l) -ne 1 ]]; then
    fail "no one error naming other.exact: $(tail -n 8 "$d/log")"
  else
    grep -o 'Cannot use load_exact: .*' "$d/log.flat" | sed 's/ Render failed.*//; s/ Fatal error.*//'
  fi
fi
checks=$((checks + 1))
if povray_run "$PATCHED_POVRAY" "$d" "$(scene mirror "" '#declare LoadExact = "other.exact";')"; then
  fail "load_exact without load_file was accepted"
elif ! { flat_log "$d" && grep -q 'load_exact "other.exact" needs load_file' "$d/log.flat"; }; then
  fail "no parse error for load_exact without load_file: $(grep -i 'error' "$d/log" | head -n 3)"
fi

finish
