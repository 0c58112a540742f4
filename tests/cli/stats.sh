# povcodec stats on real POV-Ray maps: with the scenes' truth files and without, every output
# format, the EXR error map, and the ways it refuses bad input.
source "$SRC/tests/lib.sh"
MIRROR=$SCENE_MAPS/mirror.ph
TRUTH=$SRC/scenes/mirror.truth.json

# With the truth: the five comparisons of a legacy map, and the summary.
expect 0 "$POVCODEC" stats "$MIRROR" --truth "$TRUTH"
for label in "stored legacy-edge" "stored legacy-centre" \
  "transcoded fs264-nearest from legacy-edge" "transcoded fs264-nearest from legacy-centre" \
  "fresh fs264-nearest"; do
  contains "^$label\$" "$TMP/out"
  contains "^  $label +mean [0-9.]+  rms [0-9.]+  max [0-9.]+ deg" "$TMP/out"
done
contains "^summary: [0-9]+ photons measured; excluded: none$" "$TMP/out"
contains "entropy of the stored codes: [0-9.]+ bits per photon" "$TMP/out"
contains "stored codes: [0-9]+ distinct of 32131 the legacy scheme defines" "$TMP/out"
[[ ! -s $TMP/err ]] || fail "stats printed on stderr: $(cat "$TMP/err")"

# The issue's figures on a real map: legacy transcoded to FS264 with the centre decode near
# 0.57 degrees mean, with POV-Ray's edge decode near 1.0; a fresh FS264 encode about 0.30.
expect 0 "$POVCODEC" stats "$MIRROR" --truth "$TRUTH" --format json
cp "$TMP/out" "$TMP/mirror.json"
"$PY" - "$TMP/mirror.json" <<'PYEOF' || fail "mirror.ph JSON figures"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["format_version"] == 1 and j["summary"]["format_version"] == 1
assert j["reference"] == "truth"
m = {c["label"]: c for c in j["summary"]["comparisons"]}
assert abs(m["transcoded fs264-nearest from legacy-centre"]["mean_deg"] - 0.57) < 0.02, m
assert abs(m["transcoded fs264-nearest from legacy-edge"]["mean_deg"] - 1.0) < 0.05, m
assert abs(m["fresh fs264-nearest"]["mean_deg"] - 0.302) < 0.01, m
assert m["fresh fs264-nearest"]["max_deg"] < 0.5689
assert j["summary"]["photons_excluded"] == {}
# Every row has the CSV's fields; 18 bands per comparison.
assert len(j["rows"]) == 18 * len(m)
for r in j["rows"]:
    for k in ("scheme", "measure", "source", "lat_lo_deg", "lat_hi_deg", "photons", "mean_deg",
              "rms_deg", "max_deg", "codes_available", "codes_used"):
        assert k in r, (k, r)
PYEOF

# CSV: the header, long format in a fixed order, nothing but data, the same bytes every run.
HEADER="path,scheme,measure,source,lat_lo_deg,lat_hi_deg,photons,mean_deg,rms_deg,max_deg,codes_available,codes_used,intrinsic_mean_deg,intrinsic_max_deg,section"
expect 0 "$POVCODEC" stats "$MIRROR" --truth "$TRUTH" --format csv
cp "$TMP/out" "$TMP/a.csv"
[[ $(head -n 1 "$TMP/a.csv") == "$HEADER" ]] || fail "CSV header: $(head -n 1 "$TMP/a.csv")"
expect 0 "$POVCODEC" stats "$MIRROR" --truth "$TRUTH" --format csv
cmp -s "$TMP/out" "$TMP/a.csv" || fail "two runs gave different CSV"
"$PY" - "$TMP/a.csv" "$MIRROR" <<'PYEOF' || fail "CSV layout"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 5 * 18, len(rows)
order = []
for r in rows:
    key = (r["measure"], r["scheme"], r["source"])
    if key not in order:
        order.append(key)
assert order == [("stored", "legacy-edge", ""), ("stored", "legacy-centre", ""),
                 ("transcoded", "fs264-nearest", "legacy-edge"),
                 ("transcoded", "fs264-nearest", "legacy-centre"),
                 ("fresh", "fs264-nearest", "")], order
for i in range(0, len(rows), 18):  # bands south to north within each comparison
    lo = [float(r["lat_lo_deg"]) for r in rows[i:i + 18]]
    assert lo == sorted(lo) and lo[0] == -90, lo
assert {r["path"] for r in rows} == {sys.argv[2]}, {r["path"] for r in rows}
for r in rows:
    if r["photons"] == "0":
        assert r["mean_deg"] == "" and r["max_deg"] == "", r
    else:
        assert float(r["max_deg"]) >= float(r["mean_deg"]) > 0, r
PYEOF

# A tuned16 map (converted here from the real mirror map): stats knows tuned16's own floor per
# band: every band's worst case within 3e-6 of the scheme's 0.498411 (float table) and none
# above it, band means 0.28 to 0.31 (the polar bands lowest).
expect 0 "$POVCODEC" convert --to tuned16 "$MIRROR" "$TMP/mirror16.ph"
expect 0 "$POVCODEC" stats "$TMP/mirror16.ph" --truth "$TRUTH" --format csv
"$PY" - "$TMP/out" <<'PYEOF' || fail "tuned16 intrinsic figures"
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["measure"] == "stored"]
assert len(rows) == 18 and all(r["scheme"] == "tuned16" for r in rows), rows
for r in rows:
    assert r["intrinsic_max_deg"] and r["intrinsic_mean_deg"], r
    assert 0.498408 <= float(r["intrinsic_max_deg"]) <= 0.4984115, r
    assert 0.28 < float(r["intrinsic_mean_deg"]) < 0.31, r
PYEOF

# Bands of 5 degrees and one per FS264 row.
expect 0 "$POVCODEC" stats "$MIRROR" --against fs264 --bands 5 --format csv
[[ $(($(wc -l <"$TMP/out") - 1)) -eq 36 ]] || fail "--bands 5: $(wc -l <"$TMP/out") lines"
expect 0 "$POVCODEC" stats "$MIRROR" --against fs264 --bands rows --format csv
[[ $(($(wc -l <"$TMP/out") - 1)) -eq 226 ]] || fail "--bands rows: $(wc -l <"$TMP/out") lines"

# Without a truth: the conversion costs beside each scheme's floor; a media map, both sections.
expect 0 "$POVCODEC" stats "$SCENE_MAPS/media.ph"
contains "^reference: the map's own directions, decoded by legacy-centre" "$TMP/out"
contains "^fs264-nearest$" "$TMP/out"
contains "^  legacy-centre +mean 0.0000  rms 0.0000  max 0.0000 deg" "$TMP/out"
contains "entropy of the stored codes: [0-9.]+ bits per photon \(surface [0-9.]+, media [0-9.]+\)" "$TMP/out"
expect 0 "$POVCODEC" stats "$SCENE_MAPS/media.ph" --section media --format json
"$PY" -c 'import json,sys; j=json.load(sys.stdin); s=j["summary"]; assert s["photons_surface"]==0 and s["photons_media"]>0, s' \
  <"$TMP/out" || fail "--section media"

# Every bundled scene with a truth file: exit 0 and the fresh FS264 row.
for truth in "$SRC"/scenes/*.truth.json; do
  scene=$(basename "$truth" .truth.json)
  expect 0 "$POVCODEC" stats "$SCENE_MAPS/$scene.ph" --truth "$truth"
  contains "^  fresh fs264-nearest +mean 0\.[23]" "$TMP/out"
done

# A converted map: stored FS264 codes, transcoded back to legacy, and what legacy would store.
expect 0 "$POVCODEC" convert "$MIRROR" "$TMP/fs.ph" --to fs264 -q
expect 0 "$POVCODEC" stats "$TMP/fs.ph" --truth "$TRUTH"
contains "^stored fs264-nearest$" "$TMP/out"
contains "^transcoded legacy-edge from fs264-nearest$" "$TMP/out"
contains "^fresh legacy-edge$" "$TMP/out"

# Standard input.
run "$POVCODEC" stats - --format csv <"$MIRROR"
[[ $rc -eq 0 ]] || fail "stats - exited $rc: $(cat "$TMP/err")"

# The EXR error map: an OpenEXR file (magic 76 2f 31 01); the table still on stdout.
expect 0 "$POVCODEC" stats "$MIRROR" --truth "$TRUTH" --exr "$TMP/mirror.exr" --exr-height 90
[[ $(od -An -tx1 -N4 "$TMP/mirror.exr" | tr -d ' ') == 762f3101 ]] || fail "not an EXR file"
contains "^summary:" "$TMP/out"
expect 0 "$POVCODEC" stats --help
contains "longitude -180 \(-X\) at the left edge" "$TMP/out"

# Bad truth files: one line naming the file, exit 3.
echo '{"light": [1, 2]}' >"$TMP/short.json"
expect_error 3 "short.json: \"light\" must be an array of three numbers" \
  "$POVCODEC" stats "$MIRROR" --truth "$TMP/short.json"
echo '{"light": [1, 2, 3], "mirror": {"point": [0, 0, 0], "normal": [0, 0, 0]}}' >"$TMP/flat.json"
expect_error 3 "flat.json: \"mirror.normal\" is zero" "$POVCODEC" stats "$MIRROR" --truth "$TMP/flat.json"
echo '{"light": [1, 2, 3], "miror": {}}' >"$TMP/typo.json"
expect_error 3 "typo.json: unknown key \"miror\"" "$POVCODEC" stats "$MIRROR" --truth "$TMP/typo.json"
printf '{"light": [1, 2,\n' >"$TMP/cut.json"
expect_error 3 "cut.json: byte [0-9]+: not valid JSON" "$POVCODEC" stats "$MIRROR" --truth "$TMP/cut.json"
expect_error 3 "nowhere.json: cannot open truth file" \
  "$POVCODEC" stats "$MIRROR" --truth "$TMP/nowhere.json"
# Bad maps and arguments.
expect_error 3 "nowhere.ph" "$POVCODEC" stats "$TMP/nowhere.ph"
head -c 30 "$MIRROR" >"$TMP/cut.ph"
expect_error 3 "cut.ph" "$POVCODEC" stats "$TMP/cut.ph"
expect_error 2 "bands" "$POVCODEC" stats "$MIRROR" --bands 7
expect_error 2 "against" "$POVCODEC" stats "$MIRROR" --against octahedral
expect_error 3 "cannot create a file in .*no/such/dir: No such file or directory" "$POVCODEC" stats "$MIRROR" --exr "$TMP/no/such/dir/x.exr"

finish
