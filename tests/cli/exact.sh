# Exact-direction files (POV-Ray's save_exact) in stats, convert and render, on real POV-Ray maps
# with SYNTHETIC exact files made here: for the mirror map from its truth model (scenes/
# mirror.truth.json, computed in the same double operations as povcodec's scene_model.cpp), for
# the media map from made-up directions. A file of another map is refused by every command.
source "$SRC/tests/lib.sh"
MIRROR=$SCENE_MAPS/mirror.ph
MEDIA=$SCENE_MAPS/media.ph
TRUTH=$SRC/scenes/mirror.truth.json
RECEIVER=$SRC/scenes/mirror.receiver.json

# make_exact MAP TRUTH|made-up OUT [crc-xor]: writes a synthetic exact-direction file for MAP,
# laid out as docs/format.md, "The exact-direction file", says.
make_exact() {
  "$PY" - "$@" <<'PYEOF'
import json, math, struct, sys, zlib
path, truth, out = sys.argv[1:4]
crc_xor = int(sys.argv[4]) if len(sys.argv) > 4 else 0
d = open(path, "rb").read()
ns = struct.unpack_from("<i", d, 0)[0]
nm = struct.unpack_from("<i", d, 4 + 20 * ns)[0]
records = [d[4 + 20 * i:24 + 20 * i] for i in range(ns)]
records += [d[8 + 20 * (ns + i):28 + 20 * (ns + i)] for i in range(nm)]

def normalized(a):  # vec3.cpp's normalized, operation for operation
    m = max(abs(a[0]), abs(a[1]), abs(a[2]))
    s = (a[0] / m, a[1] / m, a[2] / m)
    l = math.sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
    return (s[0] / l, s[1] / l, s[2] / l)

def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]

if truth == "made-up":
    source = None
else:  # scene_model.cpp's trueDirection for a light and one mirror
    t = json.load(open(truth))
    L, M, n = t["light"], t["mirror"]["point"], normalized(t["mirror"]["normal"])
    k = 2 * dot(sub(L, M), n)
    source = sub(L, (k * n[0], k * n[1], k * n[2]))
body, locations = b"", b""
for i, r in enumerate(records):
    p = struct.unpack_from("<3f", r, 0)
    locations += r[:12]
    if source is None:  # any unit vectors will do: these turn with the record index
        a = 0.001 * i
        v = normalized((math.cos(a), 0.3, math.sin(a)))
    else:
        v = normalized(sub(source, p))
    body += struct.pack("<3d", *v)
head = b"PVCEXACT" + struct.pack("<IIII", 1, ns, nm, zlib.crc32(locations) ^ crc_xor) + bytes(8)
data = head + body
open(out, "wb").write(data + struct.pack("<I", zlib.crc32(data)))
PYEOF
}
make_exact "$MIRROR" "$TRUTH" "$TMP/mirror.synthetic.exact" || fail "making the mirror exact file"
make_exact "$MIRROR" "$TRUTH" "$TMP/mirror.wrongcrc.exact" 1 || fail "making the wrong-CRC file"
make_exact "$MEDIA" made-up "$TMP/media.synthetic.exact" || fail "making the media exact file"

# stats --exact gives --truth's figures band for band (the labels headed by the section).
expect 0 "$POVCODEC" stats "$MIRROR" --truth "$TRUTH" --format json
cp "$TMP/out" "$TMP/truth.json"
expect 0 "$POVCODEC" stats "$MIRROR" --exact "$TMP/mirror.synthetic.exact" --format json
cp "$TMP/out" "$TMP/exact.json"
[[ -s $TMP/err ]] && fail "stats --exact printed on stderr: $(cat "$TMP/err")"
"$PY" - "$TMP/truth.json" "$TMP/exact.json" <<'PYEOF' || fail "stats --exact differs from --truth"
import json, sys
t, e = (json.load(open(f)) for f in sys.argv[1:3])
assert e["reference"] == "exact" and e["exact"].endswith("mirror.synthetic.exact"), e["reference"]
assert len(t["rows"]) == len(e["rows"]) == 5 * 18
TOL = 1e-9  # degrees; the same doubles give the same figures (measured: differences 0)
for a, b in zip(t["rows"], e["rows"]):
    assert b["section"] == "surface" and a["section"] == "all", (a, b)
    for k in ("scheme", "measure", "source", "lat_lo_deg", "photons", "codes_used"):
        assert a[k] == b[k], (k, a, b)
    for k in ("mean_deg", "rms_deg", "max_deg"):
        assert (a[k] is None) == (b[k] is None) and (a[k] is None or abs(a[k] - b[k]) <= TOL), (k, a, b)
labels = [c["label"] for c in e["summary"]["comparisons"]]
assert labels == ["surface " + c["label"] for c in t["summary"]["comparisons"]], labels
PYEOF
expect 0 "$POVCODEC" stats "$MIRROR" --exact "$TMP/mirror.synthetic.exact"
contains "^reference: each photon's exact direction from the exact-direction file " "$TMP/out"
contains "^surface stored legacy-edge$" "$TMP/out"
contains "^  surface fresh fs264-nearest +mean 0\.30[0-9]+  rms [0-9.]+  max 0\.5[0-9]+ deg" "$TMP/out"
expect 0 "$POVCODEC" stats "$MIRROR" --exact "$TMP/mirror.synthetic.exact" --format csv
[[ $(head -n 1 "$TMP/out") == *",intrinsic_max_deg,section" ]] || fail "CSV header: $(head -n 1 "$TMP/out")"
contains "^[^,]*mirror[^,]*\.ph,legacy-edge,stored,,-90\.000000,.*,surface$" "$TMP/out"

# Both sections of the media map, measured apart and labelled.
expect 0 "$POVCODEC" stats "$MEDIA" --exact "$TMP/media.synthetic.exact"
contains "^surface stored legacy-centre$" "$TMP/out"
contains "^media stored legacy-centre$" "$TMP/out"
contains "^  media fresh fs264-nearest +mean 0\.[0-9]+ " "$TMP/out"
expect 0 "$POVCODEC" stats "$MEDIA" --exact "$TMP/media.synthetic.exact" --section media
contains "^media stored legacy-edge$" "$TMP/out"
grep -q "^surface " "$TMP/out" && fail "--section media still reports surface rows"

# convert --exact --to legacy: the map POV-Ray stored, byte for byte in theta and phi for every
# photon (>= 99.99% required), bytes 0-16 untouched, and no trailer (POV-Ray's own layout).
expect 0 "$POVCODEC" convert "$MIRROR" "$TMP/legacy.ph" --exact "$TMP/mirror.synthetic.exact" --to legacy
contains "exact directions of .*mirror.synthetic.exact -> legacy, [0-9]+ surface \+ 0 media photons" "$TMP/err"
"$PY" - "$MIRROR" "$TMP/legacy.ph" <<'PYEOF' || fail "convert --exact --to legacy bytes"
import struct, sys
a, b = (open(f, "rb").read() for f in sys.argv[1:3])
assert len(b) == len(a) and b"PVCODEC\0" not in b[-32:]
n = struct.unpack_from("<i", a, 0)[0]
assert a[:4] == b[:4] and a[4 + 20 * n:len(a)] == b[4 + 20 * n:len(a)]
same = 0
for i in range(n):
    r, s = a[4 + 20 * i:24 + 20 * i], b[4 + 20 * i:24 + 20 * i]
    assert r[:17] == s[:17], i
    assert s[19] == 0, i
    same += r[17:19] == s[17:19]
assert same >= 0.9999 * n, (same, n)
print(f"{same} of {n} photons' theta and phi bytes as POV-Ray stored them")
PYEOF
# fresh_is_stored FRESH.json STORED.json SCHEME CODER [MAXDEG]: the map convert --exact wrote
# (STORED.json, its stats --exact) holds what stats calls "fresh CODER" of the original map
# (FRESH.json), band for band; with MAXDEG, its stored error stays below it.
fresh_is_stored() {
  "$PY" - "$@" <<'PYEOF'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
scheme, coder = sys.argv[3:5]
fresh = [r for r in a["rows"] if r["measure"] == "fresh" and r["scheme"] == coder]
stored = [r for r in b["rows"] if r["measure"] == "stored" and r["scheme"] == coder]
assert b["scheme"] == scheme and len(fresh) == len(stored) == 18
for x, y in zip(fresh, stored):
    for k in ("photons", "mean_deg", "max_deg", "codes_used"):
        assert x[k] == y[k], (k, x, y)
if len(sys.argv) > 5:
    m = [c for c in b["summary"]["comparisons"] if c["label"].endswith("stored " + coder)][0]
    assert 0 < m["max_deg"] < float(sys.argv[5]), m
PYEOF
}
# --to fs264: the fresh FS264 codes; measured against the exact file they are what stats calls
# "fresh fs264-nearest" of the original map, band for band.
expect 0 "$POVCODEC" convert "$MIRROR" "$TMP/fs264.ph" --exact "$TMP/mirror.synthetic.exact" --to fs264
expect 0 "$POVCODEC" stats "$TMP/fs264.ph" --exact "$TMP/mirror.synthetic.exact" --format json
fresh_is_stored "$TMP/exact.json" "$TMP/out" fs264 fs264-nearest || fail "convert --exact --to fs264 codes"
# --to oct24 (the 24-bit scheme for such maps): the fresh oct24 codes, all 24 bits of them, and
# no note that it adds no precision, since here it does: its max within oct24's exact 0.0594.
expect 0 "$POVCODEC" convert "$MIRROR" "$TMP/oct24.ph" --exact "$TMP/mirror.synthetic.exact" --to oct24
[[ $(wc -l <"$TMP/err") -eq 1 ]] || fail "convert --exact --to oct24 stderr: $(cat "$TMP/err")"
expect 0 "$POVCODEC" stats "$MIRROR" --exact "$TMP/mirror.synthetic.exact" --against oct24 --format json
cp "$TMP/out" "$TMP/exact24.json"
expect 0 "$POVCODEC" stats "$TMP/oct24.ph" --exact "$TMP/mirror.synthetic.exact" --format json
fresh_is_stored "$TMP/exact24.json" "$TMP/out" oct24 oct12-rtn 0.0594 || fail "convert --exact --to oct24 codes"

# render --exact: the same table as --truth.
expect 0 "$POVCODEC" render "$MIRROR" --truth "$TRUTH" --receiver "$RECEIVER" --size 40x60 \
  --exr "$TMP/t.exr" --format csv --threads 2
cp "$TMP/out" "$TMP/render_truth.csv"
expect 0 "$POVCODEC" render "$MIRROR" --exact "$TMP/mirror.synthetic.exact" --receiver "$RECEIVER" \
  --size 40x60 --exr "$TMP/e.exr" --format csv --threads 2
cmp -s "$TMP/out" "$TMP/render_truth.csv" ||
  fail "render --exact differs from --truth: $(diff "$TMP/out" "$TMP/render_truth.csv")"
contains "^legacy-edge,[0-9.]+,[0-9.]+,[-0-9.]+,[0-9]+," "$TMP/out"
expect 0 "$POVCODEC" render "$MIRROR" --exact "$TMP/mirror.synthetic.exact" --receiver "$RECEIVER" \
  --size 40x60 --exr "$TMP/e.exr"
contains "^directions: truth = exact from the exact-direction file .*mirror.synthetic.exact;" "$TMP/out"

# A file of another map: other counts, or the same counts and other locations. Exit 3, one line,
# and convert writes nothing.
for bad in media.synthetic.exact mirror.wrongcrc.exact; do
  case $bad in
    media*) why="holds the exact directions of [0-9]+ surface \+ [0-9]+ media photons, .*mirror\.ph has [0-9]+ surface \+ 0 media photons: not this map's exact-direction file$" ;;
    *) why="location CRC-32 0x[0-9a-f]{8} differs from .*mirror\.ph's 0x[0-9a-f]{8}: the exact directions of other photons, not this map's$" ;;
  esac
  expect_error 3 "^povcodec: .*$bad: $why" "$POVCODEC" stats "$MIRROR" --exact "$TMP/$bad"
  [[ -s $TMP/out ]] && fail "stats printed a report for $bad"
  expect_error 3 "^povcodec: .*$bad: $why" "$POVCODEC" convert "$MIRROR" "$TMP/no.ph" --exact "$TMP/$bad" --to fs264
  [[ -e $TMP/no.ph ]] && fail "convert wrote OUT with $bad"
  ls -a "$TMP" | grep -q povcodec- && fail "convert left a temporary file with $bad"
  expect_error 3 "^povcodec: .*$bad: $why" "$POVCODEC" render "$MIRROR" --exact "$TMP/$bad" \
    --receiver "$RECEIVER" --size 10x10 --exr "$TMP/no.exr"
  [[ -e $TMP/no.exr ]] && fail "render wrote an EXR with $bad"
done

# On a pipe the media count is known only when the reader gets there: a file one media photon
# short is refused there, and convert writes nothing.
"$PY" - "$TMP/media.synthetic.exact" "$TMP/media.short.exact" <<'PYEOF' || fail "making the short file"
import struct, sys, zlib
d = open(sys.argv[1], "rb").read()
ns, nm = struct.unpack_from("<II", d, 12)
x = d[:16] + struct.pack("<I", nm - 1) + d[20:32] + d[32:32 + 24 * (ns + nm - 1)]
open(sys.argv[2], "wb").write(x + struct.pack("<I", zlib.crc32(x)))
PYEOF
expect 0 "$POVCODEC" stats - --exact "$TMP/media.synthetic.exact" <"$MEDIA"
expect_error 3 "media\.short\.exact: holds the exact directions of [0-9]+ surface \+ [0-9]+ media photons, \(standard input\) has" \
  "$POVCODEC" stats - --exact "$TMP/media.short.exact" <"$MEDIA"
expect_error 3 "media\.short\.exact: holds" \
  "$POVCODEC" convert - "$TMP/no.ph" --to fs264 --exact "$TMP/media.short.exact" <"$MEDIA"
[[ -e $TMP/no.ph ]] && fail "convert wrote OUT from a pipe with a short exact file"

# A damaged file, and usage errors.
cp "$TMP/mirror.synthetic.exact" "$TMP/damaged.exact"
printf 'X' | dd of="$TMP/damaged.exact" bs=1 seek=100 conv=notrunc status=none
expect_error 3 "^povcodec: .*damaged\.exact: byte [0-9]+: CRC-32 mismatch: the file says 0x[0-9a-f]{8}, its bytes give 0x[0-9a-f]{8} \(damaged\)$" \
  "$POVCODEC" stats "$MIRROR" --exact "$TMP/damaged.exact"
expect_error 3 "^povcodec: .*mirror\.ph: byte 0: not an exact-direction file \(no PVCEXACT magic\)$" \
  "$POVCODEC" convert "$MIRROR" "$TMP/no.ph" --exact "$MIRROR" --to fs264
expect 2 "$POVCODEC" stats "$MIRROR" --exact "$TMP/mirror.synthetic.exact" --truth "$TRUTH"
expect_error 2 "--exact belongs to one map" "$POVCODEC" convert "$MIRROR" "$MEDIA" -o "$TMP" \
  --exact "$TMP/mirror.synthetic.exact" --to fs264
expect_error 2 "render needs --truth FILE or --exact FILE" "$POVCODEC" render "$MIRROR" \
  --receiver "$RECEIVER" --exr "$TMP/no.exr"
finish
