# oct24, the 24-bit scheme in bytes 17-19, through every command on real POV-Ray maps: convert
# there and back (and the note that it adds no precision), info, stats and its floor, compare,
# scheme, bench, render.
source "$SRC/tests/lib.sh"
MAP=$SCENE_MAPS/mirror.ph
MEDIA=$SCENE_MAPS/media.ph
TRUTH=$SRC/scenes/mirror.truth.json
RECEIVER=$SRC/scenes/mirror.receiver.json
cp "$MAP" "$TMP/in.ph"

# legacy -> oct24: one report line and one note on stderr, nothing on stdout; locations,
# colours and info bytes kept (compare checks them bit for bit), directions within legacy's
# 2.0 degrees (the centre decode's worst case) plus oct24's 0.06.
expect 0 "$POVCODEC" convert "$TMP/in.ph" "$TMP/oct.ph" --to oct24
[[ ! -s $TMP/out ]] || fail "convert wrote on stdout: $(head -c 200 "$TMP/out")"
[[ $(wc -l <"$TMP/err") -eq 2 ]] || fail "convert stderr: $(cat "$TMP/err")"
contains "in.ph -> .*oct.ph: legacy -> oct24, [0-9]+ surface \+ 0 media photons" "$TMP/err"
contains "^povcodec: note: oct24 cannot add precision to directions read from legacy: they keep the error they had \(oct24 is for maps shot by a POV-Ray patched for it, or written with convert --exact\)$" "$TMP/err"
cmp -s "$TMP/in.ph" "$MAP" || fail "convert modified its input"
expect 0 "$POVCODEC" compare "$TMP/in.ph" "$TMP/oct.ph" --max-angle 2.1
# The record bytes: the trailer's scheme id is 3, and bytes 17-19 of each record are the
# little-endian code of oct24's encoder applied to legacy's centre decode (checked for the
# first record against the formula in python).
"$PY" - "$TMP/in.ph" "$TMP/oct.ph" <<'PYEOF' || fail "oct24 bytes"
import math, struct, sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
t = len(b) - 32
assert b[t:t + 8] == b"PVCODEC\0" and struct.unpack_from("<I", b, t + 12)[0] == 3
n = struct.unpack_from("<i", a, 0)[0]
assert len(b) == len(a) + 32
for i in range(n):
    ra, rb = a[4 + 20 * i:24 + 20 * i], b[4 + 20 * i:24 + 20 * i]
    assert ra[:17] == rb[:17], i
    assert rb[17] | rb[18] << 8 | rb[19] << 16 < 4095 * 4095, i
# Record 0: legacy centre decode (legacy.h: theta, phi half a step from zero), then oct24.
theta, phi = struct.unpack("bb", a[4 + 17:4 + 19])
half = lambda k: k + (0.5 if k > 0 else -0.5 if k < 0 else 0)
lat = (math.copysign(63.25, theta) if abs(theta) == 63 else half(theta)) * math.pi / 127
lng = half(phi) * math.pi / 127
x, y, z = math.cos(lat) * math.cos(lng), math.sin(lat), math.cos(lat) * math.sin(lng)
s = abs(x) + abs(y) + abs(z)
u, v = x / s, z / s
if y <= 0:
    sg = lambda q: 1.0 if q >= 0 else -1.0
    u, v = (1 - abs(v)) * sg(u), (1 - abs(u)) * sg(v)
code = int(u * 2047 + 2047.5) * 4095 + int(v * 2047 + 2047.5)
got = b[4 + 17] | b[4 + 18] << 8 | b[4 + 19] << 16
assert got == code, (got, code, theta, phi)
PYEOF
checks=$((checks + 1))

# info names it and counts its codes against the 24-bit space.
expect 0 "$POVCODEC" info "$TMP/oct.ph"
contains "scheme: oct24 \(from povcodec trailer\)" "$TMP/out"
contains "distinct direction codes: [0-9]+ of 16769025 defined" "$TMP/out"
expect 0 "$POVCODEC" info "$TMP/oct.ph" --json
"$PY" -c 'import json,sys; j=json.load(open(sys.argv[1]))[0]; assert j["scheme"]=="oct24" and j["codes_defined"]==16769025, j' "$TMP/out" ||
  fail "info --json: $(head -c 300 "$TMP/out")"
checks=$((checks + 1))

# And back: oct24 -> legacy, fs264, tuned16 (per record, no table), no note; through a pipe
# with --from oct24.
for to in legacy fs264 tuned16; do
  expect 0 "$POVCODEC" convert "$TMP/oct.ph" "$TMP/back.$to.ph" --to $to
  contains "oct.ph -> .*back.$to.ph: oct24 -> $to" "$TMP/err"
  [[ $(wc -l <"$TMP/err") -eq 1 ]] || fail "oct24 -> $to: $(cat "$TMP/err")"
  expect 0 "$POVCODEC" compare "$TMP/oct.ph" "$TMP/back.$to.ph" --max-angle 2.1
done
expect 0 "$POVCODEC" compare "$TMP/in.ph" "$TMP/back.legacy.ph" --max-angle 2.1
expect 0 sh -c "\"$POVCODEC\" convert - '$TMP/pipe.ph' --from oct24 --to fs264 < '$TMP/oct.ph'"
cmp -s "$TMP/pipe.ph" "$TMP/back.fs264.ph" || fail "oct24 from a pipe converts differently"
# oct24 -> oct24 keeps the records; fs264 -> oct24 has the note too.
expect 0 "$POVCODEC" convert "$TMP/oct.ph" "$TMP/oct2.ph" --to oct24
cmp -s "$TMP/oct.ph" "$TMP/oct2.ph" || fail "oct24 -> oct24 changed the file"
expect 0 "$POVCODEC" convert "$TMP/back.fs264.ph" "$TMP/fsoct.ph" --to oct24
contains "note: oct24 cannot add precision to directions read from fs264" "$TMP/err"
expect 0 "$POVCODEC" convert "$MEDIA" "$TMP/media.oct.ph" --to oct24
expect 0 "$POVCODEC" compare "$MEDIA" "$TMP/media.oct.ph" --max-angle 2.1
expect 0 "$POVCODEC" convert "$TMP/media.oct.ph" "$TMP/media.back.ph" --to legacy
expect 0 "$POVCODEC" compare "$MEDIA" "$TMP/media.back.ph" --max-angle 2.1

# compare: two schemes of one map, and the angle that oct24 adds to an FS264 map.
expect 0 "$POVCODEC" compare "$TMP/back.fs264.ph" "$TMP/fsoct.ph" --max-angle 0.06
expect 1 "$POVCODEC" compare "$TMP/back.fs264.ph" "$TMP/fsoct.ph" --max-angle 0.0001

# stats of an oct24 map: its own coder's floor in the table (intrinsic max = the scheme's exact
# worst case), codes counted in the 24-bit space; against oct24 from a legacy map.
# scheme oct24: its header (180 strips), exact max, sampled mean.
expect 0 "$POVCODEC" scheme oct24
contains "^oct24: 180 latitude strips, 16769025 of 16777216 codes defined \(99.95% of the 24-bit code space\)$" "$TMP/out"
contains "^  oct12-rtn: max 0.05[0-9]+ deg \(exact: farthest vertex of every cell from its decoded centre\), mean 0.02[0-9]+ deg over the sphere \(sampled: 4194304 spherical Fibonacci directions\)$" "$TMP/out"
MAXDEG=$(sed -nE 's/^  oct12-rtn: max ([0-9.]+) deg \(exact: .*/\1/p' "$TMP/out")
[[ -n $MAXDEG ]] || fail "scheme oct24: no exact max line: $(head -3 "$TMP/out")"
expect 0 "$POVCODEC" stats "$TMP/oct.ph" --against oct24 fs264
contains "stored codes: [0-9]+ distinct of 16769025 the oct24 scheme defines \([0-9.]+%; 99.95% of the 24-bit code space\)" "$TMP/out"
contains "^  oct12-rtn +mean 0.0000  rms 0.0000  max 0.0000 deg .* intrinsic mean 0.02[0-9]+ max $(printf %.4f "$MAXDEG")$" "$TMP/out"
expect 0 "$POVCODEC" stats "$TMP/in.ph" --against oct24 --format csv
"$PY" - "$TMP/out" "$MAXDEG" <<'PYEOF' || fail "stats --against oct24 floor"
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["scheme"] == "oct12-rtn"]
assert len(rows) == 18, len(rows)
for r in rows:
    if int(r["photons"]):
        assert float(r["intrinsic_max_deg"]) <= float(sys.argv[2]) + 1e-6, r
        assert 0.015 < float(r["intrinsic_mean_deg"]) < 0.03, r
        assert int(r["codes_available"]) > 0, r
        # The transcode of legacy's centre into oct24 moves no photon beyond oct24's max.
        assert float(r["max_deg"]) <= float(sys.argv[2]) + 1e-9, r
PYEOF
checks=$((checks + 1))
expect 0 "$POVCODEC" stats "$TMP/oct.ph" --truth "$TRUTH"
contains "^  stored oct12-rtn +mean" "$TMP/out"
contains "^  fresh fs264-nearest +mean" "$TMP/out"
expect 0 "$POVCODEC" stats "$TMP/in.ph" --truth "$TRUTH" --against oct24 --format json
"$PY" - "$TMP/out" "$MAXDEG" <<'PYEOF' || fail "stats --truth --against oct24"
import json, sys
m = {c["label"]: c for c in json.load(open(sys.argv[1]))["summary"]["comparisons"]}
fresh = m["fresh oct12-rtn"]
# A fresh 24-bit encode of the truth: within the scheme's worst case, ~16x finer than FS264's.
assert 0 < fresh["max_deg"] <= float(sys.argv[2]) and fresh["mean_deg"] < 0.03, fresh
assert m["transcoded oct12-rtn from legacy-centre"]["mean_deg"] > 0.4, m
PYEOF
checks=$((checks + 1))

# scheme oct24 --csv: 180 strips of codes adding up to the defined ones, the same max.
expect 0 "$POVCODEC" scheme oct24 --csv
"$PY" - "$TMP/out" "$MAXDEG" <<'PYEOF' || fail "scheme oct24 --csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 180
assert sum(int(r["lng_count"]) for r in rows) == 4095 * 4095
assert abs(max(float(r["oct12-rtn_max_deg"]) for r in rows) - float(sys.argv[2])) < 1e-6
PYEOF
checks=$((checks + 1))

# bench and render take the scheme's name for its coder.
expect 0 "$POVCODEC" bench --codecs oct24 --count 2000 --set uniform --format csv
contains "^oct12-rtn," "$TMP/out"
expect 0 "$POVCODEC" bench --stability --codecs oct24
expect 0 "$POVCODEC" render "$MAP" --truth "$TRUTH" --receiver "$RECEIVER" --size 30x50 \
  --codecs oct24,fs264-nearest --format csv --exr "$TMP/r.exr"
[[ $(cut -d, -f1 "$TMP/out" | tail -n +2 | tr '\n' ' ') == "oct12-rtn fs264-nearest " ]] || fail "render rows: $(cat "$TMP/out")"
expect 0 "$POVCODEC" render "$TMP/oct.ph" --truth "$TRUTH" --receiver "$RECEIVER" --size 30x50 \
  --codecs oct24 --exr "$TMP/r2.exr"
expect_error 2 "unknown codec" "$POVCODEC" render "$MAP" --truth "$TRUTH" --receiver "$RECEIVER" --codecs oct25 --exr "$TMP/r3.exr"
finish
