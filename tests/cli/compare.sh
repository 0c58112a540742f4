# povcodec compare: exit codes a script can gate on, and the three output formats.
source "$SRC/tests/lib.sh"
MAP=$SCENE_MAPS/mirror.ph
"$POVCODEC" convert "$MAP" "$TMP/fs.ph" --to fs264 -q
"$POVCODEC" convert "$MAP" "$TMP/legacy.ph" --to legacy -q

# A map and itself, and a map and its legacy re-write (same codes, a trailer added): same.
expect 0 "$POVCODEC" compare "$MAP" "$MAP"
contains "^result: same" "$TMP/out"
expect 0 "$POVCODEC" compare "$MAP" "$TMP/legacy.ph"
contains "^direction codes: 0 of [0-9]+ differ" "$TMP/out"
# A map and its FS264 conversion: same photons, directions a fraction of a degree apart.
expect 1 "$POVCODEC" compare "$MAP" "$TMP/fs.ph"
contains "^result: different: directions differ by more than 0.0000 degrees" "$TMP/out"
expect 0 "$POVCODEC" compare "$MAP" "$TMP/fs.ph" --max-angle 1.5
expect 1 "$POVCODEC" compare "$MAP" "$TMP/fs.ph" --max-angle 0.01
# Different photons: reported as such, never as an angle.
expect 1 "$POVCODEC" compare "$MAP" "$SCENE_MAPS/pole.ph"
contains "^result: different: different photon counts" "$TMP/out"
grep -q "^all " "$TMP/out" && fail "an angle was reported for maps of different photons"
# Same count, different photons: swap two records.
"$PY" - "$MAP" "$TMP/swapped.ph" <<'PYEOF'
import sys
d = bytearray(open(sys.argv[1], "rb").read())
a, b = 4, 24
d[a:a+20], d[b:b+20] = d[b:b+20], d[a:a+20]
open(sys.argv[2], "wb").write(d)
PYEOF
expect 1 "$POVCODEC" compare "$MAP" "$TMP/swapped.ph"
contains "^result: different: not the same photons in the same order" "$TMP/out"
contains "^locations: 2 records differ" "$TMP/out"

# Machine formats: nothing but data on stdout; CSV header; JSON with format_version.
expect 1 "$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format csv
[[ $(head -1 "$TMP/out") == "scope,lat_lo_deg,lat_hi_deg,photons,mean_deg,rms_deg,max_deg" ]] || fail "csv header: $(head -1 "$TMP/out")"
[[ $(grep -c '^band,' "$TMP/out") -eq 18 && $(grep -c '^all,' "$TMP/out") -eq 1 ]] || fail "csv rows: $(cat "$TMP/out")"
expect 1 "$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format json
"$PY" -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["format_version"]==1 and j["identical"] is False and j["overall"]["max_deg"] > 0, j' "$TMP/out" || fail "json: $(head -c 300 "$TMP/out")"
# The same run twice prints the same bytes.
"$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format csv >"$TMP/a.csv" || true
"$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format csv >"$TMP/b.csv" || true
cmp -s "$TMP/a.csv" "$TMP/b.csv" || fail "compare output differs between runs"

# Bad input: 3, one line naming the file.
expect_error 3 "^povcodec: $TMP/none.ph: cannot open" "$POVCODEC" compare "$MAP" "$TMP/none.ph"
expect_error 2 "^povcodec: " "$POVCODEC" compare "$MAP"
finish
