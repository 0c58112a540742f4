# Hostile and odd maps through the CLI: every bad file gets exit 3 and one line
# "povcodec: FILE: byte OFFSET: what is wrong", no output file, the input untouched; odd but
# valid maps are read and `info` warns. Maps here are synthetic (made by python below).
source "$SRC/tests/lib.sh"
cp "$SCENE_MAPS/mirror.ph" "$TMP/good.ph"
"$POVCODEC" convert "$TMP/good.ph" "$TMP/good.fs.ph" --to fs264 -q
"$POVCODEC" convert "$TMP/good.ph" "$TMP/good.oct.ph" --to oct24 -q

"$PY" - "$TMP" <<'PYEOF'
import os, struct, sys, zlib
d = sys.argv[1]
good = open(os.path.join(d, "good.ph"), "rb").read()
fs = open(os.path.join(d, "good.fs.ph"), "rb").read()
def w(name, data): open(os.path.join(d, name), "wb").write(data)
w("empty.ph", b"")
for n in range(1, 8): w(f"short{n}.ph", good[:n])
w("negative.ph", struct.pack("<ii", -3, 0))
w("toolarge.ph", struct.pack("<i", 1000000) + good[4:])
w("junk.ph", good + b"not a trailer")
w("truncrec.ph", good[:4 + 20 * 10 + 7])
t = len(fs) - 32
def retrailer(body, trailer):
    trailer = bytearray(trailer)
    trailer[28:32] = struct.pack("<I", zlib.crc32(bytes(trailer[:28])))
    return body + bytes(trailer)
bad = bytearray(fs); bad[t + 28] ^= 1; w("badcrc.ph", bytes(bad))
tr = bytearray(fs[t:]); tr[8] = 9; w("badversion.ph", retrailer(fs[:t], tr))
tr = bytearray(fs[t:]); tr[16] ^= 0xff; w("badtable.ph", retrailer(fs[:t], tr))
body = bytearray(fs); body[100] ^= 1; w("badbody.ph", bytes(body))
# The same faults in an oct24 map's trailer (scheme id 3), and trailers that mix its id with
# another scheme's checksum or name an id beyond it.
oc = open(os.path.join(d, "good.oct.ph"), "rb").read()
assert struct.unpack_from("<I", oc, t + 12)[0] == 3
tr = bytearray(oc[t:]); tr[16] ^= 0x01; w("oct_badtable.ph", retrailer(oc[:t], tr))
tr = bytearray(oc[t:]); tr[16:20] = fs[t + 16:t + 20]; w("oct_fstable.ph", retrailer(oc[:t], tr))
tr = bytearray(fs[t:]); tr[12:16] = struct.pack("<I", 3); w("fs_as_oct.ph", retrailer(fs[:t], tr))
tr = bytearray(oc[t:]); tr[12:16] = struct.pack("<I", 5); w("oct_id5.ph", retrailer(oc[:t], tr))
bad = bytearray(oc); bad[t + 20] ^= 1; w("oct_badcrc.ph", bytes(bad))
body = bytearray(oc); body[4 + 19] ^= 1; w("oct_badbody.ph", bytes(body))
w("oct_truncated.ph", oc[:-5])
# Odd but valid: NaN and Inf locations, exponent 0 with mantissas, info byte 7, legacy theta 100
# and phi -128 (codes POV-Ray never writes).
odd = bytearray(good)
def rec(i): return 4 + 20 * i
odd[rec(0):rec(0) + 4] = struct.pack("<f", float("nan"))
odd[rec(1) + 4:rec(1) + 8] = struct.pack("<f", float("inf"))
odd[rec(2) + 12:rec(2) + 16] = bytes([10, 20, 30, 0])
odd[rec(3) + 16] = 7
odd[rec(4) + 17] = 100
odd[rec(5) + 18] = 0x80
w("odd.ph", bytes(odd))
# The same records in another order: every record valid, the order not POV-Ray's kd-tree.
import random
n = struct.unpack_from("<i", good, 0)[0]
recs = [good[rec(i):rec(i) + 20] for i in range(n)]
random.Random(1).shuffle(recs)
w("shuffled.ph", good[:4] + b"".join(recs) + good[rec(n):])
# A big-endian map: counts and floats byte-swapped.
s = struct.unpack_from("<i", good, 0)[0]
out = struct.pack(">i", s)
for i in range(s):
    r = good[rec(i):rec(i) + 20]
    out += struct.pack(">3f", *struct.unpack("<3f", r[:12])) + r[12:]
out += struct.pack(">i", 0)
w("bigendian.ph", out)
PYEOF

bad() {  # bad FILE REGEX: info and convert both refuse it the same way
  local f=$TMP/$1 pattern=$2
  local before
  before=$(md5sum "$f")
  expect_error 3 "^povcodec: $f: $pattern" "$POVCODEC" info "$f"
  expect_error 3 "^povcodec: $f: $pattern" "$POVCODEC" convert "$f" "$TMP/out.ph" --to fs264
  [[ ! -e "$TMP/out.ph" ]] || { fail "$1: output left behind"; rm -f "$TMP/out.ph"; }
  [[ "$(md5sum "$f")" == "$before" ]] || fail "$1: input modified"
}
bad empty.ph "byte 0: empty file"
for n in 1 2 3; do bad short$n.ph "byte 0: file is $n bytes: truncated surface photon count"; done
for n in 4 5 6 7; do bad short$n.ph "byte 0: surface photon count [0-9]+ needs"; done
bad negative.ph "byte 0: negative surface photon count -3"
bad toolarge.ph "byte 0: surface photon count 1000000 needs 20000004 bytes but the file has"
bad junk.ph "byte [0-9]+: 13 bytes after the media section are not a povcodec trailer"
bad truncrec.ph "byte 0: surface photon count [0-9]+ needs"
bad badcrc.ph "byte [0-9]+: trailer CRC mismatch"
bad badversion.ph "byte [0-9]+: unknown trailer version 9"
bad badtable.ph "byte [0-9]+: table checksum does not match this build's fs264 table"
bad badbody.ph "byte [0-9]+: body CRC mismatch"
bad oct_badtable.ph "byte [0-9]+: table checksum does not match this build's oct24 table"
bad oct_fstable.ph "byte [0-9]+: table checksum does not match this build's oct24 table"
bad fs_as_oct.ph "byte [0-9]+: table checksum does not match this build's oct24 table"
bad oct_id5.ph "byte [0-9]+: unknown direction scheme id 5"
bad oct_badcrc.ph "byte [0-9]+: trailer CRC mismatch"
bad oct_badbody.ph "byte [0-9]+: body CRC mismatch"
bad oct_truncated.ph "byte [0-9]+: 27 bytes after the media section are not a povcodec trailer"
expect_error 3 "^povcodec: $TMP: is a directory" "$POVCODEC" info "$TMP"

# Through a pipe the reader cannot look ahead: a truncated record is found where it ends.
expect_error 3 "^povcodec: \(standard input\): byte 204: file ends inside surface photon 10 of [0-9]+ \(truncated record\)" \
  sh -c "\"$POVCODEC\" info - < '$TMP/truncrec.ph'"
expect_error 3 "^povcodec: \(standard input\): byte 0: empty input" sh -c "\"$POVCODEC\" info - < /dev/null"

# Odd but valid: read, with a warning for each oddity; the info byte 7 is no kd-tree axis, so
# the kd-tree check fails (exit 1, after the report).
expect 1 "$POVCODEC" info "$TMP/odd.ph"
contains "kd-tree: NOT as POV-Ray builds it" "$TMP/out"
contains "^povcodec: $TMP/odd.ph: kd-tree check failed: the surface record order is not the tree POV-Ray builds" "$TMP/err"
contains "warning: surface: 2 photons with a NaN or infinite location" "$TMP/err"
contains "warning: surface: 1 photons with RGBE exponent 0 but non-zero mantissas" "$TMP/err"
contains "warning: surface: 1 info bytes above 2" "$TMP/err"
contains "warning: surface: 2 legacy direction codes that POV-Ray never writes" "$TMP/err"
expect 0 "$POVCODEC" convert "$TMP/odd.ph" "$TMP/odd.fs.ph" --to fs264
contains "2 legacy codes POV-Ray never writes" "$TMP/err"

# info's kd-tree line is a check: a real map passes (exit 0), its records shuffled fail (exit 1,
# the report still printed, the warnings and one line saying so on stderr), and a bad map among them still makes exit 3.
expect 0 "$POVCODEC" info "$TMP/good.ph"
contains "kd-tree: ok" "$TMP/out"
expect 1 "$POVCODEC" info "$TMP/good.ph" "$TMP/shuffled.ph"
contains "^povcodec: $TMP/shuffled.ph: kd-tree check failed: the surface record order is not the tree POV-Ray builds" "$TMP/err"
grep -q "good.ph: kd-tree" "$TMP/err" && fail "the real map failed the kd-tree check"
contains "kd-tree: NOT as POV-Ray builds it: [1-9][0-9]* axis mismatches" "$TMP/out"
expect 1 "$POVCODEC" info --json "$TMP/shuffled.ph"
contains '"ok": false' "$TMP/out"
expect 3 "$POVCODEC" info "$TMP/shuffled.ph" "$TMP/negative.ph"

# Big-endian: recognised from the counts, read right, written back in its own order.
expect 0 "$POVCODEC" info "$TMP/bigendian.ph"
contains "byte order: big-endian" "$TMP/out"
"$POVCODEC" info "$TMP/good.ph" | grep -E "bounds|kd-tree|distinct" >"$TMP/le.txt"
grep -E "bounds|kd-tree|distinct" "$TMP/out" >"$TMP/be.txt"
cmp -s "$TMP/le.txt" "$TMP/be.txt" || fail "big-endian map reads differently: $(diff "$TMP/le.txt" "$TMP/be.txt")"
expect 0 "$POVCODEC" convert "$TMP/bigendian.ph" "$TMP/be.fs.ph" --to fs264
expect 0 "$POVCODEC" compare "$TMP/good.fs.ph" "$TMP/be.fs.ph"
expect 0 "$POVCODEC" info "$TMP/bigendian.ph" --endian big
expect_error 3 "^povcodec: $TMP/bigendian.ph: byte 0: " "$POVCODEC" info "$TMP/bigendian.ph" --endian little
finish
