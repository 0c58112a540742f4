# povcodec scheme: the row tables of legacy and FS264, their code-space use and exact errors.
source "$SRC/tests/lib.sh"

expect 0 "$POVCODEC" scheme fs264
contains "^fs264: 226 rows, 65536 of 65536 codes defined \(100.0% of the 16-bit code space\)$" "$TMP/out"
contains "^  fs264-nearest: max 0.5688[0-9]+ deg \(exact: " "$TMP/out"
contains "^  fs264-seed: max 0.6459[0-9]+ deg \(exact: " "$TMP/out"
# Row 113, the first north of the equator: 458 codes from code 32768.
contains "^  113   113    0.4000    0.0000    0.8000        458     32768" "$TMP/out"

expect 0 "$POVCODEC" scheme legacy
contains "^legacy: 127 rows, 32131 of 65536 codes defined \(49.0% of the 16-bit code space\)$" "$TMP/out"
contains "^  legacy-edge: max 2.0042[0-9]+ deg .*mean 0.978[0-9]+ deg" "$TMP/out"
contains "^  legacy-centre: .*mean 0.498[0-9]+ deg" "$TMP/out"

# CSV: one line per row, LngCount adding up to the codes defined, LatBase the running sum.
expect 0 "$POVCODEC" scheme fs264 --csv
cp "$TMP/out" "$TMP/fs.csv"
expect 0 "$POVCODEC" scheme legacy --csv
cp "$TMP/out" "$TMP/legacy.csv"
"$PY" - "$TMP/fs.csv" "$TMP/legacy.csv" <<'PYEOF' || fail "scheme CSV"
import csv, sys
for path, rows_, codes, coders in ((sys.argv[1], 226, 65536, ("fs264-nearest", "fs264-seed")),
                                   (sys.argv[2], 127, 32131, ("legacy-edge", "legacy-centre"))):
    rows = list(csv.DictReader(open(path)))
    assert len(rows) == rows_, (path, len(rows))
    base = 0
    for r in rows:
        assert int(r["lat_base"]) == base, r
        base += int(r["lng_count"])
        for c in coders:
            assert 0 < float(r[c + "_mean_deg"]) < float(r[c + "_max_deg"]), r
    assert base == codes, (path, base)
    assert float(rows[0]["lat_lo_deg"]) == -90 and float(rows[-1]["lat_hi_deg"]) == 90
PYEOF

# The intrinsic error over the sphere as EXR.
expect 0 "$POVCODEC" scheme fs264 --csv --exr "$TMP/fs.exr" --exr-height 64
[[ $(od -An -tx1 -N4 "$TMP/fs.exr" | tr -d ' ') == 762f3101 ]] || fail "not an EXR file"
grep -aq "fs264-nearest.error_deg" "$TMP/fs.exr" || fail "no fs264-nearest.error_deg channel"

expect_error 2 "scheme" "$POVCODEC" scheme octahedral
expect_error 3 "cannot write EXR" "$POVCODEC" scheme legacy --exr "$TMP/no/such/dir/x.exr"

finish
