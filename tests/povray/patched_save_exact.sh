# save_exact in the patched POV-Ray (patch 0004; issue 17's exact-direction file, format in the
# project notes: magic PVCEXACT, version 1, counts, CRC-32 of the map's location bytes, 24 bytes
# a photon, final CRC-32). Checked here from the file's bytes alone:
#  - the layout, counts equal to the map's, the location CRC of the map saved with it, the CRC;
#  - save_exact leaves the map as it is (byte-identical to the same shoot without it);
#  - mirror, pole, pole_up and grazing (the scenes with a truth model, scenes/NAME.truth.json):
#    every exact direction agrees with the scene's truth (normalize(L' - p)) to 1e-6 rad, and
#    POV-Ray's legacy encoding of it gives the stored theta and phi bytes (>= 99.99%);
#  - fs264 on the mirror scene, and legacy on the media and beam scenes (both sections, no truth
#    model) the same way.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"

# check_exact MAP EXACT TRUTH|- LEGACY(0/1): prints a summary line, exits 1 with the reason.
check_exact() {
  "$PY" - "$@" <<'PYEOF'
import json, math, struct, sys, zlib
mp, ep, truth, legacy = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] == "1"
m, e = open(mp, "rb").read(), open(ep, "rb").read()
def fail(msg):
    print(msg); sys.exit(1)
s = struct.unpack_from("<i", m, 0)[0]
n_media = struct.unpack_from("<i", m, 4 + 20 * s)[0]
starts = [4 + 20 * i for i in range(s)] + [8 + 20 * s + 20 * i for i in range(n_media)]
n = s + n_media
if len(e) != 32 + 24 * n + 4: fail("size %d, expected 32 + 24 x %d + 4" % (len(e), n))
if e[:8] != b"PVCEXACT": fail("magic %r" % e[:8])
version, es, em, loc_crc = struct.unpack_from("<IIII", e, 8)
if version != 1: fail("version %d" % version)
if (es, em) != (s, n_media): fail("counts %d, %d; the map has %d, %d" % (es, em, s, n_media))
if e[24:32] != b"\0" * 8: fail("reserved bytes not zero")
want = 0
for r in starts: want = zlib.crc32(m[r:r + 12], want)
if loc_crc != want: fail("location CRC %08x, the map's is %08x" % (loc_crc, want))
if struct.unpack_from("<I", e, len(e) - 4)[0] != zlib.crc32(e[:-4]): fail("final CRC mismatch")
dirs = [struct.unpack_from("<3d", e, 32 + 24 * i) for i in range(n)]
worst_len = max(abs(x * x + y * y + z * z - 1) for x, y, z in dirs)
if worst_len > 1e-6: fail("a direction is not unit length: %g" % worst_len)
out = "%d surface, %d media photons; |d|^2 - 1 at most %.1e" % (s, n_media, worst_len)
if truth != "-":
    t = json.load(open(truth))
    L, P, N = t["light"], t["mirror"]["point"], t["mirror"]["normal"]
    k = math.sqrt(sum(c * c for c in N)); N = [c / k for c in N]
    dist = sum((L[i] - P[i]) * N[i] for i in range(3))
    Lm = [L[i] - 2 * dist * N[i] for i in range(3)]
    worst = 0
    for r, d in zip(starts, dirs):
        p = struct.unpack_from("<3f", m, r)
        v = [Lm[i] - p[i] for i in range(3)]; k = math.sqrt(sum(c * c for c in v))
        v = [c / k for c in v]
        cx = (d[1] * v[2] - d[2] * v[1], d[2] * v[0] - d[0] * v[2], d[0] * v[1] - d[1] * v[0])
        worst = max(worst, math.atan2(math.sqrt(sum(c * c for c in cx)), sum(d[i] * v[i] for i in range(3))))
    if worst > 1e-6: fail("an exact direction is %.3g rad from the truth" % worst)
    out += "; truth within %.2e rad" % worst
if legacy:
    same = 0
    for r, (x, y, z) in zip(starts, dirs):
        dl = math.sqrt(x * x + z * z)
        phi = math.acos(x / dl) if dl > 0 else 0.0
        if z < 0: phi = -phi
        theta = math.acos(min(dl, 1.0))
        if y < 0: theta = -theta
        code = (int(theta * 127.0 / math.pi), int(phi * 127.0 / math.pi))
        same += struct.unpack_from("<bb", m, r + 17) == code
    share = same / n if n else 1
    if share < 0.9999: fail("legacy encoding of the exact directions matches %d of %d stored codes" % (same, n))
    out += "; legacy encode of them = stored bytes for %d of %d" % (same, n)
print(out)
PYEOF
}

# name code truth legacy(0/1) [declarations]
# The fs264 and tuned16 cases also check patch 0006: their plain shoot encodes in batches, the
# save_exact shoot one photon at a time, and the two maps must be the same bytes.
# pole, pole_up and grazing have truth models too; beam (no truth file) fills both sections.
for case in "mirror legacy $SRC/scenes/mirror.truth.json 1" "mirror fs264 $SRC/scenes/mirror.truth.json 0" \
            "pole legacy $SRC/scenes/pole.truth.json 1" "pole_up legacy $SRC/scenes/pole_up.truth.json 1" \
            "grazing legacy $SRC/scenes/grazing.truth.json 1" "media legacy - 1" "media tuned16 - 0" \
            "beam legacy - 1"; do
  read -r name code truth legacy <<<"$case"
  d=$TMP/$name.$code
  # One thread (+WT1) for both shoots compared below: POV-Ray 3.7 shoots photons on every render
  # thread and merges their maps as the threads finish, so under load two 2-thread shoots of one
  # scene can store the same photons in another order (seen once, on beam, in a loaded full run).
  povray_run "$PATCHED_POVRAY" "$d" "$(scene "$name" "$code" "#declare ExactFile = \"$name.exact\";")" +WT1 || true
  check_rendered "$name $code save_exact" "$d" || continue
  checks=$((checks + 1))
  if [[ ! -s $d/$name.exact ]]; then
    fail "$name $code: no exact file: $(grep -i 'exact\|warning' "$d/log" | head -n 3)"
    continue
  fi
  checks=$((checks + 1))
  if summary=$(check_exact "$d/$name.ph" "$d/$name.exact" "$truth" "$legacy"); then
    echo "$name $code: $summary"
  else
    fail "$name $code: $summary"
  fi
  # The map is the one the same shoot saves without save_exact.
  povray_run "$PATCHED_POVRAY" "$d.plain" "$(scene "$name" "$code")" +WT1 || true
  checks=$((checks + 1))
  if [[ ! -s $d.plain/$name.ph ]]; then
    fail "$name $code: the shoot without save_exact saved no map: $(tail -n 3 "$d.plain/log")"
  elif ! cmp -s "$d/$name.ph" "$d.plain/$name.ph"; then
    fail "$name $code: save_exact changed the saved map: $(cmp "$d/$name.ph" "$d.plain/$name.ph" 2>&1 | head -n 1)"
  fi
done

# A damaged exact file is caught by the checks above (they can fail): one flipped direction byte.
d=$TMP/mirror.legacy
if [[ -s $d/mirror.exact ]]; then
  "$PY" -c "import sys; b = bytearray(open(sys.argv[1], 'rb').read()); b[40] ^= 0x10; open(sys.argv[2], 'wb').write(b)" \
    "$d/mirror.exact" "$TMP/damaged.exact"
  checks=$((checks + 1))
  if check_exact "$d/mirror.ph" "$TMP/damaged.exact" "$SRC/scenes/mirror.truth.json" 1 >/dev/null; then
    fail "a damaged exact file passed the checks"
  fi
fi

finish
