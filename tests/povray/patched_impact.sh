# load_exact (patch 0005) and tools/render_impact.sh on the mirror scene at 64 x 48, 3000 photons:
#  - the script runs: same photons in all four maps, the two exact renders identical, a table
#    row per scheme; a copy of the scene without the hooks gives the same table, unchanged (the
#    Photon_* options drive it); a scene without photons, or with an include file that is not
#    there, fails with POV-Ray's own message; POV-Ray's sample phot_met_glass.pov (colors.inc,
#    glass.inc from the system's include folder) runs unchanged;
#  - the photons light pixels in the exact render (against photons off);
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
# The photons light the floor in the exact render (lit pixels > 0). On this scene's plain
# diffuse floor every scheme rendered pixel-identical to the exact render (RMSE 0 at 64x48),
# so no ordering of the schemes is asserted here.
checks=$((checks + 1))
lit=$(awk -F'\t' '$1 == "legacy.exr" { print $3 }' "$t")
[[ ${lit:-0} -gt 0 ]] || fail "no lit pixels: $(cat "$t")"

# The scene as it is: render_impact drives it through the Photon_* options, so the mirror scene
# with its own save_file and no hooks gives the same table as with them.
mkdir -p "$TMP/plain"
sed -e '/#ifndef (MapFile)/d; /#ifndef (LoadMap)/d; /ExactFile\|LoadExact/d' \
  -e 's/#if (LoadMap) load_file #else save_file #end MapFile/save_file "own.ph"/' \
  "$SRC/scenes/mirror.pov" >"$TMP/plain/mirror.pov"
checks=$((checks + 1))
grep -q '#if (LoadMap)' "$TMP/plain/mirror.pov" && fail "the plain copy still has the MapFile hook"
expect 0 bash "$SRC/tools/render_impact.sh" -o "$TMP/impact2" -W 64 -H 48 -c 3000 "$TMP/plain/mirror.pov"
checks=$((checks + 1))
cmp -s "$t" "$TMP/impact2/mirror/table.tsv" ||
  fail "the scene without hooks: another table: $(diff "$t" "$TMP/impact2/mirror/table.tsv")"
checks=$((checks + 1))
compgen -G "$TMP/impact2/mirror/*.hooked.pov" >/dev/null && fail "render_impact rewrote a copy of the scene"

# A scene without a photons block: POV-Ray's warning and exit 3, nothing saved.
printf 'global_settings { assumed_gamma 1 }\ncamera { location -5 look_at 0 }\n' >"$TMP/plain/none.pov"
expect 3 bash "$SRC/tools/render_impact.sh" -o "$TMP/impact3" -W 16 -H 12 "$TMP/plain/none.pov"
contains "the shoot saved no none.ph" "$TMP/err"
contains "Photon_\* options are ignored" "$TMP/err"
# An include file none of the folders holds: POV-Ray's own error line, exit 3.
printf '#include "no_such_file.inc"\n' >"$TMP/plain/missing.pov"
expect 3 bash "$SRC/tools/render_impact.sh" -o "$TMP/impact4" -W 16 -H 12 "$TMP/plain/missing.pov"
contains "Parse Error.*no_such_file.inc" "$TMP/err"

# One of POV-Ray's sample scenes (Debian's povray-examples, listed in tools/dev.sh deps), which
# includes colors.inc and glass.inc from the installed POV-Ray's include folder: it runs
# unchanged, a row per scheme.
sample=/usr/share/doc/povray/examples/lights/phot_met_glass.pov
checks=$((checks + 1))
if [[ ! -f $sample ]]; then
  fail "no $sample: install povray-examples (tools/dev.sh deps)"
else
  grep -q '#include "colors.inc"' "$sample" || fail "$sample no longer includes colors.inc"
  expect 0 bash "$SRC/tools/render_impact.sh" -o "$TMP/impact5" -W 32 -H 24 "$sample"
  checks=$((checks + 1))
  [[ $(grep -c '^| phot_met_glass | ' "$TMP/out") -eq 4 ]] ||
    fail "phot_met_glass: not four scheme rows: $(cat "$TMP/out") $(tail -n 5 "$TMP/err")"
fi

# The labelled picture (tools/impact_picture.py): a PNG; with every error zero it says so in
# place of a scale, with a scale it draws one; a table without scheme rows is refused.
png_magic() { [[ $(od -An -tx1 -N8 "$1" | tr -d ' ') == 89504e470d0a1a0a ]]; }
checks=$((checks + 1))
png_magic "$TMP/impact/mirror/strip.png" || fail "render_impact wrote no labelled strip.png"
expect 0 /usr/bin/python3 "$SRC/tools/impact_picture.py" "$TMP/impact/mirror/panels.png" "$t" \
  "$TMP/scaled.png" --scale 0.01 --title "a scale"
checks=$((checks + 1))
png_magic "$TMP/scaled.png" || fail "impact_picture.py --scale 0.01 wrote no PNG"
head -n 1 "$t" >"$TMP/empty.tsv"
expect_error 3 "^impact_picture: .*empty.tsv: no scheme rows$" /usr/bin/python3 "$SRC/tools/impact_picture.py" \
  "$TMP/impact/mirror/panels.png" "$TMP/empty.tsv" "$TMP/none.png" --scale 0
checks=$((checks + 1))
[[ ! -e $TMP/none.png ]] || fail "impact_picture.py wrote a picture from an empty table"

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
