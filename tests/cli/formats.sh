# One output convention (issue 26, item 3): --format text|csv|json on every data command, the old
# spellings (--csv, --json, table) still accepted, every input in the machine formats (a failed
# one with its error and exit code), scheme names in any case.
source "$SRC/tests/lib.sh"
M=$SCENE_MAPS/mirror.ph
for sub in info compare scheme stats bench render; do
  "$POVCODEC" "$sub" --help >"$TMP/help"
  contains "^  --format text\|csv\|json( |$)" "$TMP/help"
done
# info: CSV with a path column, JSON with every map; the failed one carries its error.
printf 'junk' >"$TMP/bad.ph"
expect 3 "$POVCODEC" info --format json "$TMP/bad.ph" "$M"
"$PY" - "$TMP/out" "$TMP/bad.ph" "$M" <<'PYEOF' || fail "info --format json: $(head -c 400 "$TMP/out")"
import json, sys
j = json.load(open(sys.argv[1]))
assert [o["path"] for o in j] == sys.argv[2:4], j
assert j[0]["exit_code"] == 3 and "error" in j[0] and "scheme" not in j[0], j[0]
assert j[1]["exit_code"] == 0 and j[1]["scheme"] == "legacy", j[1]
PYEOF
expect 3 "$POVCODEC" info --format csv "$TMP/bad.ph" "$M"
[[ $(head -1 "$TMP/out") == path,scheme,* ]] || fail "info csv header: $(head -1 "$TMP/out")"
[[ $(grep -c . "$TMP/out") -eq 3 ]] || fail "info csv: a row per map: $(cat "$TMP/out")"
grep -q "^$TMP/bad.ph,,,,,,,,,,,.*,3$" "$TMP/out" || fail "info csv: the failed map's row: $(cat "$TMP/out")"
grep -q "^$M,legacy,.*,0$" "$TMP/out" || fail "info csv: the good map's row: $(cat "$TMP/out")"
# compare and stats: a map that fails still gives JSON on stdout, naming it, with its error and
# exit code (a script reading the JSON sees the failure, not an empty document).
expect 3 "$POVCODEC" compare "$TMP/bad.ph" "$M" --format json
"$PY" -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["a"] == sys.argv[2] and j["b"] == sys.argv[3] and j["exit_code"] == 3 and sys.argv[2] in j["error"], j' \
  "$TMP/out" "$TMP/bad.ph" "$M" || fail "compare --format json of a bad map: $(head -c 300 "$TMP/out")"
expect 3 "$POVCODEC" stats "$TMP/bad.ph" --format json
"$PY" -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["map"] == sys.argv[2] and j["exit_code"] == 3 and sys.argv[2] in j["error"], j' \
  "$TMP/out" "$TMP/bad.ph" || fail "stats --format json of a bad map: $(head -c 300 "$TMP/out")"
# The old spellings, hidden but working.
expect 0 "$POVCODEC" info --json "$M"
"$PY" -c 'import json,sys; assert json.load(open(sys.argv[1]))[0]["scheme"] == "legacy"' "$TMP/out" || fail "info --json"
expect 0 "$POVCODEC" scheme fs264 --csv
cp "$TMP/out" "$TMP/old.csv"
expect 0 "$POVCODEC" scheme fs264 --format csv
cmp -s "$TMP/out" "$TMP/old.csv" || fail "scheme --csv differs from --format csv"
expect 0 "$POVCODEC" scheme fs264 --format json
"$PY" -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["scheme"] == "fs264" and len(j["rows"]) > 100 and j["coders"][0]["max_deg"] > 0.5' "$TMP/out" || fail "scheme json"
expect 0 "$POVCODEC" compare "$M" "$M" --format table
cp "$TMP/out" "$TMP/table.txt"
expect 0 "$POVCODEC" compare "$M" "$M" --format text
cmp -s "$TMP/out" "$TMP/table.txt" || fail "--format table (old) differs from --format text"
"$POVCODEC" info --help | tr -s ' \n' ' ' | grep -q -- "--json still works" || fail "info --help does not say --json still works"
"$POVCODEC" scheme --help | tr -s ' \n' ' ' | grep -q -- "--csv still works" || fail "scheme --help does not say --csv still works"
# Scheme names in any case (the README writes FS264).
expect 0 "$POVCODEC" convert "$M" "$TMP/fs.ph" --to FS264 -q
expect 0 "$POVCODEC" info "$TMP/fs.ph"
contains "scheme: fs264" "$TMP/out"
expect 0 "$POVCODEC" scheme FS264 --format CSV
expect 0 "$POVCODEC" compare "$M" "$TMP/fs.ph" --from-b FS264 --legacy-decode Centre
expect 0 "$POVCODEC" stats "$M" --against FS264 Legacy
finish
