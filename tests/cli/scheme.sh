# povcodec scheme: the row tables of legacy, FS264 and tuned16, their code-space use, exact
# errors and horizon safety.
source "$SRC/tests/lib.sh"

expect 0 "$POVCODEC" scheme fs264
contains "^fs264: 226 rows, 65536 of 65536 codes defined \(100.0% of the 16-bit code space\)$" "$TMP/out"
contains "^  fs264-nearest: max 0.5688[0-9]+ deg \(exact: " "$TMP/out"
contains "^  fs264-seed: max 0.6459[0-9]+ deg \(exact: " "$TMP/out"
# Row 113, the first north of the equator: 458 codes from code 32768.
contains "^  113   113    0.4000    0.0000    0.8000        458     32768" "$TMP/out"

# tuned16 (tuned16.h): 244 rows, none on the equator, one coder (nearest, float table). Its
# exact max with that table is 0.509852 (0.509850 with the trig centres, tuned16.h), mean
# 0.300748.
expect 0 "$POVCODEC" scheme tuned16
contains "^tuned16: 244 rows, 65536 of 65536 codes defined \(100.0% of the 16-bit code space\)$" "$TMP/out"
contains "^  tuned16: max 0.509852 deg \(exact: .*mean 0.30074[0-9]+ deg over the sphere$" "$TMP/out"
# Row 122, the first north of the equator (its mirror, row 121, the last south of it): 440
# codes from code 32768, its cell from the equator up to twice its latitude (centred in it, as
# FS264's row 113 is in 0 .. 0.8 above), its worst case the sphere's.
contains "^  122   122    0.2860    0.0000    0.5721        440     32768    0.4802[0-9]   0.5094[0-9]   0.2698[0-9]$" "$TMP/out"
# Horizon safety (horizon.h): no direction within 1 degree of the horizon decoded onto it or
# across it, for tuned16 and both FS264 coders; legacy's theta byte 0 flattens them all.
contains "^    horizon: 0 of 262144 directions within 1 deg of it lost \(0 decoded onto it, 0 across it\)$" "$TMP/out"
expect 0 "$POVCODEC" scheme fs264
checks=$((checks + 1))
[[ $(grep -c "^    horizon: 0 of 262144 directions" "$TMP/out") -eq 2 ]] ||
  fail "fs264: not both coders horizon-safe: $(grep horizon "$TMP/out")"

expect 0 "$POVCODEC" scheme legacy
contains "^legacy: 127 rows, 32131 of 65536 codes defined \(49.0% of the 16-bit code space\)$" "$TMP/out"
contains "^  legacy-edge: max 2.0042[0-9]+ deg .*mean 0.978[0-9]+ deg" "$TMP/out"
contains "^  legacy-centre: .*mean 0.498[0-9]+ deg" "$TMP/out"
contains "^    horizon: 262144 of 262144 directions within 1 deg of it lost \(262144 decoded onto it, 0 across it\), all within 1.0000 deg of it$" "$TMP/out"

# CSV: one line per row, LngCount adding up to the codes defined, LatBase the running sum.
expect 0 "$POVCODEC" scheme fs264 --csv
cp "$TMP/out" "$TMP/fs.csv"
expect 0 "$POVCODEC" scheme legacy --csv
cp "$TMP/out" "$TMP/legacy.csv"
expect 0 "$POVCODEC" scheme tuned16 --csv
cp "$TMP/out" "$TMP/tuned16.csv"
"$PY" - "$TMP/fs.csv" "$TMP/legacy.csv" "$TMP/tuned16.csv" <<'PYEOF' || fail "scheme CSV"
import csv, sys
base_columns = ["row", "row_code", "lat_deg", "lat_lo_deg", "lat_hi_deg", "lng_count", "lat_base",
                "cell_area_deg2"]
for path, rows_, codes, coders in ((sys.argv[1], 226, 65536, ("fs264-nearest", "fs264-seed")),
                                   (sys.argv[2], 127, 32131, ("legacy-edge", "legacy-centre")),
                                   (sys.argv[3], 244, 65536, ("tuned16",))):
    header = open(path).readline().strip().split(",")
    assert header == base_columns + [c + s for c in coders for s in ("_max_deg", "_mean_deg")], header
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
expect 0 "$POVCODEC" scheme tuned16 --exr "$TMP/t16.exr" --exr-height 64
[[ $(od -An -tx1 -N4 "$TMP/t16.exr" | tr -d ' ') == 762f3101 ]] || fail "tuned16: not an EXR file"
grep -aq "tuned16.error_deg" "$TMP/t16.exr" || fail "no tuned16.error_deg channel"

# An unknown scheme is a usage error, one line naming the ones there are.
expect_error 2 "scheme" "$POVCODEC" scheme octahedral
expect_error 2 "tuned17 not in \{legacy,fs264,oct24,tuned16,tuned16-v1\}" "$POVCODEC" scheme tuned17
expect_error 3 "cannot create a file in .*no/such/dir: No such file or directory" "$POVCODEC" scheme legacy --exr "$TMP/no/such/dir/x.exr"

finish
