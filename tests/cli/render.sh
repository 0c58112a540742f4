# povcodec render on the fixture's mirror map: exit codes, the EXR's channels (read from its
# header here; the pixels are read back with OpenEXR in irradiance_test), the PNG, thread-count
# independence, output formats, and one-line errors for bad receiver files.
source "$SRC/tests/lib.sh"
MAP=$SCENE_MAPS/mirror.ph
TRUTH=$SRC/scenes/mirror.truth.json
RECEIVER=$SRC/scenes/mirror.receiver.json

# EXR header: prints "WIDTH HEIGHT" then one "NAME TYPE" line per channel (type 2 = FLOAT).
exr_channels() {
  "$PY" - "$1" <<'PYEOF'
import struct, sys
d = open(sys.argv[1], "rb").read()
assert d[:4] == b"\x76\x2f\x31\x01", "not an EXR file"
i, attrs = 8, {}
while d[i] != 0:
    name_end = d.index(b"\0", i); name = d[i:name_end].decode()
    type_end = d.index(b"\0", name_end + 1)
    size = struct.unpack_from("<i", d, type_end + 1)[0]
    attrs[name] = d[type_end + 5:type_end + 5 + size]
    i = type_end + 5 + size
x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"])
print(x1 - x0 + 1, y1 - y0 + 1)
c = attrs["channels"]; j = 0
while c[j] != 0:
    e = c.index(b"\0", j); print(c[j:e].decode(), struct.unpack_from("<i", c, e + 1)[0]); j = e + 17
PYEOF
}

# The mirror scene on its bumpy floor: table on stdout, EXR and PNG written.
expect 0 "$POVCODEC" render "$MAP" --truth "$TRUTH" --receiver "$RECEIVER" --size 60x100 \
  --exr "$TMP/m.exr" --png "$TMP/m.png" --threads 2
contains "^stored codes equal to the legacy encode of the truth: ([0-9]+) of \1$" "$TMP/out"
contains "^  legacy-edge +[0-9.]+% +[0-9.]+% +[-+][0-9.]+%$" "$TMP/out"
contains "^  fs264-nearest +[0-9.]+% +[0-9.]+% +[-+][0-9.]+%$" "$TMP/out"
[[ -s $TMP/err ]] && fail "stderr not empty: $(cat "$TMP/err")"
cp "$TMP/out" "$TMP/table2"
exr_channels "$TMP/m.exr" >"$TMP/channels" || fail "EXR header unreadable"
[[ $(head -1 "$TMP/channels") == "60 100" ]] || fail "EXR size: $(head -1 "$TMP/channels")"
want="fs264-nearest.Y 2
fs264-nearest.error.Y 2
gather.count 2
gather.radius 2
legacy-edge.Y 2
legacy-edge.error.Y 2
truth.Y 2"
[[ $(tail -n +2 "$TMP/channels" | sort) == "$want" ]] || fail "EXR channels: $(cat "$TMP/channels")"
checks=$((checks + 1))
"$PY" - "$TMP/m.png" <<'PYEOF' || fail "not a PNG of a sensible size"
import struct, sys
d = open(sys.argv[1], "rb").read()
assert d[:8] == b"\x89PNG\r\n\x1a\n" and d[12:16] == b"IHDR"
w, h = struct.unpack(">II", d[16:24])
assert w > 3 * 60 and h > 2 * 100, (w, h)
PYEOF

# One thread or two: the same file, byte for byte.
expect 0 "$POVCODEC" render "$MAP" --truth "$TRUTH" --receiver "$RECEIVER" --size 60x100 \
  --exr "$TMP/m1.exr" --threads 1
cmp -s "$TMP/m.exr" "$TMP/m1.exr" || fail "EXR differs between 1 and 2 threads"
cmp -s "$TMP/out" "$TMP/table2" || fail "table differs between 1 and 2 threads"

# Other codecs: one estimate and one error channel each, the truth always.
expect 0 "$POVCODEC" render "$MAP" --truth "$TRUTH" --receiver "$RECEIVER" --size 30x50 \
  --codecs fs264-seed,smith16,legacy-centre --exr "$TMP/c.exr" --format csv
[[ $(head -1 "$TMP/out") == "codec,rmse_rel,max_rel,bias_rel,lit_pixels,truth_mean" ]] || fail "csv header: $(head -1 "$TMP/out")"
[[ $(cut -d, -f1 "$TMP/out" | tail -n +2 | tr '\n' ' ') == "fs264-seed smith16 legacy-centre " ]] || fail "csv rows: $(cat "$TMP/out")"
exr_channels "$TMP/c.exr" | tail -n +2 | cut -d' ' -f1 | sort | tr '\n' ' ' >"$TMP/names"
[[ $(cat "$TMP/names") == "fs264-seed.Y fs264-seed.error.Y gather.count gather.radius legacy-centre.Y legacy-centre.error.Y smith16.Y smith16.error.Y truth.Y " ]] || fail "channels: $(cat "$TMP/names")"
checks=$((checks + 1))
expect 0 "$POVCODEC" render "$MAP" --truth "$TRUTH" --receiver "$RECEIVER" --size 30x50 \
  --exr "$TMP/j.exr" --format json --radius 0.5 --gather 10,50
"$PY" -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["format_version"]==1 and j["gather_radius"]==0.5 and not j["gather_radius_automatic"] and [c["codec"] for c in j["codecs"]]==["legacy-edge","fs264-nearest"] and j["codecs"][0]["rmse_rel"] > j["codecs"][1]["rmse_rel"] > 0, j' "$TMP/out" || fail "json: $(head -c 400 "$TMP/out")"
checks=$((checks + 1))

# Usage errors: exit 2, one line.
expect_error 2 'unknown codec "nope"' "$POVCODEC" render "$MAP" --truth "$TRUTH" \
  --receiver "$RECEIVER" --exr "$TMP/x.exr" --codecs legacy-edge,nope
expect_error 2 "--size: expected WxH" "$POVCODEC" render "$MAP" --truth "$TRUTH" \
  --receiver "$RECEIVER" --exr "$TMP/x.exr" --size 100
expect_error 2 "exr" "$POVCODEC" render "$MAP" --truth "$TRUTH" --receiver "$RECEIVER"

# Bad receiver files: exit 3, one line naming the file.
bad() {  # bad NAME CONTENT REGEX
  printf '%s' "$2" >"$TMP/$1.json"
  expect_error 3 "^povcodec: $TMP/$1.json: $3" "$POVCODEC" render "$MAP" --truth "$TRUTH" \
    --receiver "$TMP/$1.json" --exr "$TMP/x.exr"
}
good='"corner": [0, 0, 0], "u": [1, 0, 0], "v": [0, 0, 1], "normal": [0, 1, 0]'
bad notjson '{"corner": [0, 0' "byte [0-9]+: not valid JSON"
bad array '[1, 2, 3]' "a receiver file is a JSON object"
bad missing '{"corner": [0, 0, 0], "u": [1, 0, 0], "v": [0, 0, 1]}' 'missing "normal"'
bad unknown "{$good, \"colour\": 1}" 'unknown key "colour"'
bad short '{"corner": [0, 0], "u": [1, 0, 0], "v": [0, 0, 1], "normal": [0, 1, 0]}' '"corner" must be an array of three numbers'
bad skew '{"corner": [0, 0, 0], "u": [1, 0, 0], "v": [1, 0, 1], "normal": [0, 1, 0]}' '"u" and "v" are not perpendicular'
bad tilted '{"corner": [0, 0, 0], "u": [1, 0, 0], "v": [0, 0, 1], "normal": [0, 1, 1]}' '"normal" is not perpendicular'
bad zero '{"corner": [0, 0, 0], "u": [0, 0, 0], "v": [0, 0, 1], "normal": [0, 1, 0]}' '"u" is zero'
bad bumpkey "{$good, \"bump\": {\"amplitude\": 1, \"freq\": 2}}" 'unknown key "freq" in "bump"'
bad bumpfreq "{$good, \"bump\": {\"amplitude\": 1, \"frequency\": -2}}" '"bump.frequency" must be a positive number'
bad bumpnum "{$good, \"bump\": {\"amplitude\": \"x\", \"frequency\": 2}}" '"bump.amplitude" must be a number'
expect_error 3 "$TMP/none.json: cannot open receiver file" "$POVCODEC" render "$MAP" \
  --truth "$TRUTH" --receiver "$TMP/none.json" --exr "$TMP/x.exr"
[[ -e $TMP/x.exr ]] && fail "an EXR was written despite the errors"

# Other bad input: exit 3, one line.
expect_error 3 "none.truth.json" "$POVCODEC" render "$MAP" --truth "$TMP/none.truth.json" \
  --receiver "$RECEIVER" --exr "$TMP/x.exr"
expect_error 3 "^povcodec: $TMP/nodir/m.exr: " "$POVCODEC" render "$MAP" --truth "$TRUTH" \
  --receiver "$RECEIVER" --size 10x10 --exr "$TMP/nodir/m.exr"
# Memory (render --help: 112 bytes a surface photon with two codecs, checked before reading).
# Sparse files of zero records: they claim 20 bytes a photon but take no disk.
sparse_map() {
  "$PY" - "$1" "$2" <<'PYEOF'
import struct, sys
n = int(sys.argv[2])
with open(sys.argv[1], "wb") as f:
    f.write(struct.pack("<i", n)); f.seek(4 + 20 * n); f.write(struct.pack("<i", 0))
PYEOF
}
# Every photon at the origin, lit straight from above: the model explains all of them.
echo '{"light": [0, 40, 0]}' >"$TMP/light.truth.json"
# Above the old 4,000,000-photon limit: rendered (0.45 GB).
sparse_map "$TMP/big.ph" 4000001
expect 0 "$POVCODEC" render "$TMP/big.ph" --truth "$TMP/light.truth.json" --receiver "$RECEIVER" \
  --size 10x10 --exr "$TMP/big.exr" --threads 2
contains "^$TMP/big.ph: legacy map, 4000001 surface photons, 4000001 rendered" "$TMP/out"
# More than the machine's physical memory (2^31 - 1 photons: 240 GB) is refused before reading.
sparse_map "$TMP/huge.ph" 2147483647
expect_error 3 "^povcodec: $TMP/huge.ph: 2147483647 surface photons need about 240.5[0-9] GB to render \(112 bytes a photon with 2 codecs; render --help\), more than the [0-9.]+ GB the process may use \(the physical memory\)$" \
  "$POVCODEC" render "$TMP/huge.ph" --truth "$TMP/light.truth.json" --receiver "$RECEIVER" \
  --exr "$TMP/x.exr"
# AddressSanitizer reserves terabytes of address space for its shadow memory at start-up, more
# than any ulimit -v leaves: the address-space checks run in the release build only.
if [[ -n ${ASAN_OPTIONS:-} ]]; then
  echo "address-space limit checks skipped under AddressSanitizer"
else
  # Under an address-space limit of 1 GB (ulimit -v): 20,000,001 photons (2.24 GB) are refused,
  # the fixture's small map still renders.
  sparse_map "$TMP/large.ph" 20000001
  limited() { (ulimit -v 1000000 && "$@"); }
  expect_error 3 "^povcodec: $TMP/large.ph: 20000001 surface photons need about 2.2[0-9] GB to render .*, more than the [0-9.]+ GB the process may use \(its address-space limit, ulimit -v\)$" \
    limited "$POVCODEC" render "$TMP/large.ph" --truth "$TMP/light.truth.json" \
    --receiver "$RECEIVER" --exr "$TMP/x.exr" --threads 2
  expect 0 limited "$POVCODEC" render "$MAP" --truth "$TRUTH" --receiver "$RECEIVER" --size 30x50 \
    --exr "$TMP/small.exr" --threads 2
  # An exact-direction file is held whole: one larger than the limit is refused before reading
  # (sparse, and not even a valid file: the size decides first).
  truncate -s 2G "$TMP/big.exact"
  expect_error 3 "^povcodec: $TMP/big.exact: render holds the exact-direction file in memory \(2.15 GB\), more than the [0-9.]+ GB the process may use \(its address-space limit, ulimit -v\)$" \
    limited "$POVCODEC" render "$MAP" --exact "$TMP/big.exact" --receiver "$RECEIVER" \
    --exr "$TMP/x.exr"
  [[ -e $TMP/x.exr ]] && fail "an EXR was written for a refused map"
  checks=$((checks + 1))
fi

finish
