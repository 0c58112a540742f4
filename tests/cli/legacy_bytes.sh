# convert --to legacy writes POV-Ray's own bytes: no trailer (issue 26, item 6). A legacy map
# converted to legacy is the same file; legacy -> fs264 -> legacy gives back POV-Ray's map byte
# for byte where the directions survive the round trip, and only direction bytes elsewhere.
source "$SRC/tests/lib.sh"

# changed_rows A B: the legacy theta bytes of the records whose bytes differ, "theta:count"
# sorted; fails when anything but bytes 17-18 (theta, phi) differs, or the sizes differ.
changed_rows() {
  "$PY" - "$1" "$2" <<'PYEOF'
import collections, struct, sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
if len(a) != len(b):
    sys.exit(f"sizes differ: {len(a)} and {len(b)}")
s = struct.unpack_from("<i", a, 0)[0]
m = struct.unpack_from("<i", a, 4 + 20 * s)[0]
offsets = [4 + 20 * i for i in range(s)] + [8 + 20 * s + 20 * i for i in range(m)]
rows = collections.Counter()
for o in offsets:
    ra, rb = a[o:o + 20], b[o:o + 20]
    if ra == rb:
        continue
    if ra[:17] != rb[:17] or ra[19] != rb[19]:
        sys.exit(f"byte {o}: more than the direction differs")
    rows[struct.unpack("b", ra[17:18])[0]] += 1
print(" ".join(f"{t}:{n}" for t, n in sorted(rows.items())))
PYEOF
}

for map in "$SCENE_MAPS"/*.ph; do
  name=$(basename "$map" .ph)
  [[ -f $SRC/scenes/$name.pov ]] || continue
  # legacy -> legacy: the same file.
  expect 0 "$POVCODEC" convert "$map" "$TMP/$name.same.ph" --to legacy -q
  cmp -s "$map" "$TMP/$name.same.ph" || fail "$name: convert --to legacy of POV-Ray's map changed its bytes"
  expect 0 "$POVCODEC" info "$TMP/$name.same.ph"
  contains "scheme: legacy \(no trailer: POV-Ray's own format\)" "$TMP/out"
  # --trailer: POV-Ray's bytes, then the 32-byte trailer.
  expect 0 "$POVCODEC" convert "$map" "$TMP/$name.trailer.ph" --to legacy --trailer -q
  checks=$((checks + 1))
  [[ $(stat -c %s "$TMP/$name.trailer.ph") -eq $(($(stat -c %s "$map") + 32)) ]] &&
    cmp -s "$map" <(head -c "$(stat -c %s "$map")" "$TMP/$name.trailer.ph") ||
    fail "$name: --trailer is not POV-Ray's bytes plus a 32-byte trailer"
  expect 0 "$POVCODEC" info "$TMP/$name.trailer.ph"
  contains "scheme: legacy \(from povcodec trailer\)" "$TMP/out"
  # legacy -> fs264 -> legacy.
  expect 0 "$POVCODEC" convert "$map" "$TMP/$name.fs.ph" --to fs264 -q
  expect 0 "$POVCODEC" convert "$TMP/$name.fs.ph" "$TMP/$name.back.ph" --to legacy -q
  checks=$((checks + 1))
  if ! rows=$(changed_rows "$map" "$TMP/$name.back.ph"); then
    fail "$name: legacy -> fs264 -> legacy: $rows"
    continue
  fi
  echo "$name: rows (theta byte:photons) whose codes did not survive: ${rows:-none}"
  # Where no code moved the round trip is POV-Ray's file, byte for byte.
  if [[ -z $rows ]]; then
    cmp -s "$map" "$TMP/$name.back.ph" || fail "$name: no code changed, yet the bytes differ"
    survived+=("$name")
  fi
done
# The scenes whose photons stay below about 57 degrees of latitude come back byte for byte
# (measured: mirror, beam, grazing); pole, media and glass_caustic have photons above it.
checks=$((checks + 1))
[[ " ${survived[*]} " == *" mirror "* && " ${survived[*]} " == *" beam "* ]] ||
  fail "expected mirror and beam to survive legacy -> fs264 -> legacy byte for byte: ${survived[*]}"

# Every legacy code POV-Ray writes (theta -63..63, phi -127..127), one photon each: below
# |theta| 40 (latitude about 57 degrees) each survives but phi 127, the cell at the +-180
# degree seam, whose centre re-encodes across the seam; above it FS264's error leaves the
# narrowing legacy cells.
"$PY" - "$TMP/all.ph" <<'PYEOF'
import struct, sys
recs = [bytes(17) + struct.pack("bb", t, p) + bytes(1) for t in range(-63, 64) for p in range(-127, 128)]
open(sys.argv[1], "wb").write(struct.pack("<i", len(recs)) + b"".join(recs) + struct.pack("<i", 0))
PYEOF
expect 0 "$POVCODEC" convert "$TMP/all.ph" "$TMP/all.fs.ph" --to fs264 -q
expect 0 "$POVCODEC" convert "$TMP/all.fs.ph" "$TMP/all.back.ph" --to legacy -q
"$PY" - "$TMP/all.ph" "$TMP/all.back.ph" <<'PYEOF' || fail "every legacy code: the round trip is not as stated"
import struct, sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
assert len(a) == len(b)
n = struct.unpack_from("<i", a, 0)[0]
for i in range(n):
    o = 4 + 20 * i
    t, p = struct.unpack("bb", a[o + 17:o + 19])
    moved = a[o:o + 20] != b[o:o + 20]
    if abs(t) < 40:
        assert moved == (p == 127), (t, p)
assert sum(a[o:o + 20] != b[o:o + 20] for o in range(4, 4 + 20 * n, 20) if abs(a[o + 17] - 256 * (a[o + 17] > 127)) >= 40) > 0
PYEOF
finish
