# povcodec bench: machine formats carry data only, rows in registry order, usage errors exit 2,
# --stability exits 0 when every cell passes. Small counts: this checks the harness, not speed.
source "$SRC/tests/lib.sh"

expect 0 "$POVCODEC" bench --list
cp "$TMP/out" "$TMP/names"
codecs=$(wc -l <"$TMP/names")
[[ $codecs -ge 10 ]] || fail "bench --list names only $codecs codecs"
grep -qx "oct8-rtn" "$TMP/names" || fail "oct8-rtn is not in bench --list"
[[ $(tail -n 1 "$TMP/names") == float3 ]] || fail "float3 is not the last row"

# CSV: the header, one row per codec and set, registry order, 14 fields, nothing on stderr.
expect 0 "$POVCODEC" bench --count 500 --format csv
header="codec,bits,set,mean_deg,rms_deg,max_deg,max_kind,sampled_max_deg,bound_deg,horizon_share,encode_ns,decode_ns,encode_vs_oct8,decode_vs_oct8"
[[ $(head -n 1 "$TMP/out") == "$header" ]] || fail "csv header: $(head -n 1 "$TMP/out")"
rows=$(($(wc -l <"$TMP/out") - 1))
[[ $rows -eq $((codecs * 3)) ]] || fail "csv has $rows rows, expected $((codecs * 3))"
[[ -s "$TMP/err" ]] && fail "bench wrote to stderr without a terminal: $(head -c 300 "$TMP/err")"
awk -F, 'NR > 1 && NF != 14 { bad = 1 } END { exit bad }' "$TMP/out" || fail "a csv row without 14 fields"
tail -n +2 "$TMP/out" | cut -d, -f1 | awk 'NR % 3 == 1' >"$TMP/order"
cmp -s "$TMP/order" "$TMP/names" || fail "csv rows are not in registry order"
tail -n +2 "$TMP/out" | cut -d, -f3 | head -n 3 | tr '\n' ' ' | grep -q "^uniform poles equator $" ||
  fail "sets are not uniform, poles, equator"
contains "^oct8-rtn,16,uniform,.*,exact,.*,1\.0000,1\.0000$" "$TMP/out"
contains "^float3,96,uniform,.*,sampled," "$TMP/out"
# Horizon safety (horizon.h): FS264 keeps every direction on its side; legacy's theta byte 0
# flattens the whole 1-degree band.
checks=$((checks + 1))
awk -F, '$1 == "fs264-nearest" && $10 != 0 { bad = 1 } $1 == "legacy-edge" && $10 != 1 { bad = 1 }
         END { exit bad }' "$TMP/out" || fail "horizon_share: $(grep -E '^(fs264-nearest|legacy-edge),' "$TMP/out")"

# One set, some codecs, in the order asked.
expect 0 "$POVCODEC" bench --count 300 --set poles --codecs sf16,oct8-precise --format csv
[[ $(wc -l <"$TMP/out") -eq 3 ]] || fail "two codecs, one set: $(cat "$TMP/out")"
[[ $(sed -n 2p "$TMP/out" | cut -d, -f1,3) == "sf16,poles" ]] || fail "first row: $(sed -n 2p "$TMP/out")"

# JSON: format_version 1 and the same rows.
expect 0 "$POVCODEC" bench --count 300 --set equator --codecs oct8-rtn,float3 --format json
"$PY" - "$TMP/out" <<'PYEOF' || fail "bench json"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["format_version"] == 1, j
assert [r["codec"] for r in j["rows"]] == ["oct8-rtn", "float3"], j["rows"]
r = j["rows"][0]
assert r["set"] == "equator" and r["max_kind"] == "exact" and r["encode_vs_oct8"] == 1.0, r
assert 0 < r["mean_deg"] < r["max_deg"], r
PYEOF

# The table, for people.
expect 0 "$POVCODEC" bench --count 300 --codecs oct8-rtn --set uniform
contains "^codec +bits +set +mean" "$TMP/out"
contains "^oct8-rtn +16 +uniform " "$TMP/out"

# Usage errors: one line, exit 2.
expect_error 2 "unknown codec 'no-such-codec'" "$POVCODEC" bench --codecs oct8-rtn,no-such-codec
expect 2 "$POVCODEC" bench --set nowhere
expect 2 "$POVCODEC" bench --format xml
expect 2 "$POVCODEC" bench --count 0

# Stability: these codecs pass every cell (exit 0); the matrix names every family.
expect 0 "$POVCODEC" bench --stability --codecs oct8-rtn,oct12-precise,sf16-table,snorm8x3,float3
contains "^codec +poles +pole-ulp +seam +signed-0 +axes +tiny +huge +denormal +edges +cells +random +nan +\+inf +-inf +zero$" "$TMP/out"
contains "^All pass\.$" "$TMP/out"
expect 0 "$POVCODEC" bench --stability --codecs sf16 --format csv
contains "^codec,family,valid,inputs,failures,worst_deg,result$" "$TMP/out"
contains "^sf16,cells,1,[1-9][0-9]*,0,0\.6[01][0-9]*,ok$" "$TMP/out"
# Every codec has a cell-boundary hook: ring codes and float3 too (no "-" in the cells column).
expect 0 "$POVCODEC" bench --stability --codecs tuned16,fs264-seed,fs24,float3 --format csv
for c in tuned16 fs264-seed fs24 float3; do contains "^$c,cells,1,[1-9][0-9]*,0,.*,ok$" "$TMP/out"; done
expect_error 2 "unknown codec 'nope'" "$POVCODEC" bench --stability --codecs nope

finish
