# povcodec compare: exit codes a script can gate on, and the three output formats.
source "$SRC/tests/lib.sh"
MAP=$SCENE_MAPS/mirror.ph
"$POVCODEC" convert "$MAP" "$TMP/fs.ph" --to fs264 -q
"$POVCODEC" convert "$MAP" "$TMP/legacy.ph" --to legacy -q

# A map and itself, and a map and its legacy re-write (same codes, POV-Ray's bytes): same.
expect 0 "$POVCODEC" compare "$MAP" "$MAP"
contains "^result: same" "$TMP/out"
expect 0 "$POVCODEC" compare "$MAP" "$TMP/legacy.ph"
contains "^direction codes: 0 of [0-9]+ differ" "$TMP/out"
contains "^result: same: same photons, same directions" "$TMP/out"
# A map and its FS264 conversion: same photons, directions a fraction of a degree apart, within
# the default tolerance: legacy's and FS264's exact worst cases added, as povcodec scheme prints
# them, and stated (issue 26: this used to exit 1 unless --max-angle was given).
# The worst cases as povcodec scheme computes them: legacy's with compare's default decode
# (centre), FS264's the larger of its two encoders' (a map converted with either passes).
"$POVCODEC" scheme legacy --format json >"$TMP/legacy.json"
"$POVCODEC" scheme fs264 --format json >"$TMP/fs264.json"
read -r leg fs sum twice < <("$PY" - "$TMP/legacy.json" "$TMP/fs264.json" <<'PYEOF'
import json, sys
leg = {c["codec"]: c["max_deg"] for c in json.load(open(sys.argv[1]))["coders"]}["legacy-centre"]
fs = max(c["max_deg"] for c in json.load(open(sys.argv[2]))["coders"])
print("%.4f %.4f %.4f %.4f" % (leg, fs, leg + fs, 2 * leg))
PYEOF
)
expect 0 "$POVCODEC" compare "$MAP" "$TMP/fs.ph"
contains "^result: same: same photons; directions within $sum degrees" "$TMP/out"
contains "^tolerance: $sum deg \(legacy $leg \+ fs264 $fs deg, the two schemes' exact worst cases" "$TMP/out"
# --max-angle 0 is exact.
expect 1 "$POVCODEC" compare "$MAP" "$TMP/fs.ph" --max-angle 0
contains "^result: different: directions differ by more than 0.0000 degrees" "$TMP/out"
contains "^tolerance: 0\.0000 deg \(--max-angle\)" "$TMP/out"
# A direction moved further than the schemes allow: exit 1 by default. One photon's theta byte
# of a legacy copy moved by 20 rows (about 28 degrees).
"$PY" - "$MAP" "$TMP/moved.ph" <<'PYEOF'
import sys
d = bytearray(open(sys.argv[1], "rb").read())
d[4 + 17] = (d[4 + 17] + 20) % 256 if d[4 + 17] < 40 or d[4 + 17] > 200 else d[4 + 17] - 20
open(sys.argv[2], "wb").write(d)
PYEOF
expect 1 "$POVCODEC" compare "$MAP" "$TMP/moved.ph"
contains "^result: different: directions differ by more than $twice degrees" "$TMP/out"
expect 1 "$POVCODEC" compare "$TMP/moved.ph" "$TMP/fs.ph"
contains "^result: different: directions differ by more than $sum degrees" "$TMP/out"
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
expect 1 "$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format csv --max-angle 0
[[ $(head -1 "$TMP/out") == "a,b,scope,lat_lo_deg,lat_hi_deg,photons,mean_deg,rms_deg,max_deg" ]] || fail "csv header: $(head -1 "$TMP/out")"
[[ $(grep -c "^$MAP,$TMP/fs.ph,band," "$TMP/out") -eq 18 && $(grep -c "^$MAP,$TMP/fs.ph,all," "$TMP/out") -eq 1 ]] || fail "csv rows: $(cat "$TMP/out")"
# A band without photons: empty figures in CSV, null in JSON, never 0.
grep -qE ',band,[^,]+,[^,]+,0,,,$' "$TMP/out" || fail "csv: no empty band, or its figures are not empty: $(cat "$TMP/out")"
grep -qE ',band,[^,]+,[^,]+,0,0' "$TMP/out" && fail "csv: an empty band has figures 0"
expect 1 "$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format json --max-angle 0
"$PY" -c 'import json,sys; b=[x for x in json.load(open(sys.argv[1]))["bands"] if x["photons"]==0]; assert b and all(x["mean_deg"] is None and x["max_deg"] is None for x in b), b' "$TMP/out" || fail "json: empty bands are not null"
# JSON tells same photons from same directions: a conversion is the one, not the other.
expect 0 "$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format json
"$PY" - "$TMP/out" <<'PYEOF' || fail "json: $(head -c 300 "$TMP/out")"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["format_version"] == 1 and j["overall"]["max_deg"] > 0, j
assert j["same_photons"] is True and j["same_directions"] is False, j
assert j["within_tolerance"] is True and j["same"] is True, j
assert j["tolerance_from"] == "schemes" and j["tolerance_deg"] > 2, j
assert "identical" not in j, j
PYEOF
expect 1 "$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format json --max-angle 0
"$PY" -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["same_photons"] and not j["same_directions"] and not j["within_tolerance"] and not j["same"] and j["tolerance_from"] == "--max-angle" and j["tolerance_deg"] == 0, j' "$TMP/out" || fail "json --max-angle 0: $(head -c 300 "$TMP/out")"
expect 0 "$POVCODEC" compare "$MAP" "$MAP" --format json
"$PY" -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["same_photons"] and j["same_directions"] and j["same"], j' "$TMP/out" || fail "json of a map and itself: $(head -c 300 "$TMP/out")"
# The same run twice prints the same bytes.
"$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format csv >"$TMP/a.csv" || true
"$POVCODEC" compare "$MAP" "$TMP/fs.ph" --format csv >"$TMP/b.csv" || true
cmp -s "$TMP/a.csv" "$TMP/b.csv" || fail "compare output differs between runs"

# Bad input: 3, one line naming the file.
expect_error 3 "^povcodec: $TMP/none.ph: cannot open" "$POVCODEC" compare "$MAP" "$TMP/none.ph"
expect_error 2 "^povcodec: " "$POVCODEC" compare "$MAP"
finish
