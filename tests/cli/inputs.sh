# Issue 27's povcodec cases: an exact-direction file is an input no output may replace (by path,
# symbolic link or hard link), and the JSON inputs (--truth, --receiver) are bounded and checked:
# a number beyond a double, a huge file, /dev/zero, a folder and receiver geometry out of range
# each get exit 3 and one line naming the file and the field.
source "$SRC/tests/lib.sh"
MIRROR=$SCENE_MAPS/mirror.ph
TRUTH=$SRC/scenes/mirror.truth.json
RECEIVER=$SRC/scenes/mirror.receiver.json

# An exact-direction file of MAP (exact_file.h's layout) with made-up unit directions.
"$PY" - "$MIRROR" "$TMP/e.exact" <<'PYEOF'
import math, struct, sys, zlib
d = open(sys.argv[1], "rb").read()
ns = struct.unpack_from("<i", d, 0)[0]
nm = struct.unpack_from("<i", d, 4 + 20 * ns)[0]
records = [d[4 + 20 * i:24 + 20 * i] for i in range(ns)]
records += [d[8 + 20 * (ns + i):28 + 20 * (ns + i)] for i in range(nm)]
body = b""
for i in range(ns + nm):
    a = 0.001 * i
    v = (math.cos(a) * 0.9578, 0.2873, math.sin(a) * 0.9578)
    l = math.sqrt(sum(c * c for c in v))
    body += struct.pack("<3d", *(c / l for c in v))
locations = b"".join(r[:12] for r in records)
data = b"PVCEXACT" + struct.pack("<IIII", 1, ns, nm, zlib.crc32(locations)) + bytes(8) + body
open(sys.argv[2], "wb").write(data + struct.pack("<I", zlib.crc32(data)))
PYEOF
cp "$TMP/e.exact" "$TMP/e.orig"
reset() {  # e.exact as made, link.exact a symbolic link to it, hard.exact a hard link of it
  rm -f "$TMP/e.exact" "$TMP/link.exact" "$TMP/hard.exact"
  cp "$TMP/e.orig" "$TMP/e.exact"
  ln -s e.exact "$TMP/link.exact"
  ln "$TMP/e.exact" "$TMP/hard.exact"
}
unchanged() {  # the exact file still holds its bytes (then reset, for the next case)
  checks=$((checks + 1))
  cmp -s "$TMP/e.exact" "$TMP/e.orig" || fail "$1: the exact file was replaced"
  reset
}
reset
# The file is good: every command reads it.
expect 0 "$POVCODEC" convert "$MIRROR" "$TMP/fresh.ph" --to fs264 --exact "$TMP/e.exact" -q

# Item 3 of the issue: an output that is the exact file, by its path, a symbolic link to it or a
# hard link of it, is refused (exit 3), the exact file untouched.
for out in "$TMP/e.exact" "$TMP/link.exact" "$TMP/hard.exact"; do
  expect_error 3 "^povcodec: $out: is the input file $TMP/e.exact; povcodec never writes over" \
    "$POVCODEC" convert "$MIRROR" "$out" --to fs264 --exact "$TMP/e.exact"
  unchanged "convert OUT $out"
  expect_error 3 "^povcodec: $out: is the input file $TMP/e.exact" \
    "$POVCODEC" stats "$MIRROR" --exact "$TMP/e.exact" --exr "$out"
  unchanged "stats --exr $out"
  expect_error 3 "^povcodec: $out: is the input file $TMP/e.exact" "$POVCODEC" render "$MIRROR" \
    --exact "$TMP/e.exact" --receiver "$RECEIVER" --size 16x16 --exr "$out"
  unchanged "render --exr $out"
  expect_error 3 "^povcodec: $out: is the input file $TMP/e.exact" "$POVCODEC" render "$MIRROR" \
    --exact "$TMP/e.exact" --receiver "$RECEIVER" --size 16x16 --exr "$TMP/r.exr" --png "$out"
  unchanged "render --png $out"
done
# Through the other name: the hard link read, the path written.
expect_error 3 "^povcodec: $TMP/e.exact: is the input file $TMP/hard.exact" \
  "$POVCODEC" convert "$MIRROR" "$TMP/e.exact" --to fs264 --exact "$TMP/hard.exact"
unchanged "convert with --exact through the hard link"

# Item 6 of the issue: JSON numbers beyond a double are one line naming the file and the field
# (they were "internal error: [json.exception.out_of_range.406] ...").
printf '{"light": [1e400, 1.4, -1.3]}' >"$TMP/overflow.json"
expect_error 3 "^povcodec: $TMP/overflow.json: byte [0-9]+: \"light\[0\]\": 1e400 is out of range" \
  "$POVCODEC" stats "$MIRROR" --truth "$TMP/overflow.json"
printf '{"light": [0, 1, 0], "mirror": {"point": [0, 0, 0], "normal": [0, -1e999, 0]}}' \
  >"$TMP/overflow2.json"
expect_error 3 "^povcodec: $TMP/overflow2.json: byte [0-9]+: \"mirror.normal\[1\]\": -1e999 is out of range" \
  "$POVCODEC" render "$MIRROR" --truth "$TMP/overflow2.json" --receiver "$RECEIVER" --exr "$TMP/o.exr"
printf '{"corner": [0, 0, 0], "u": [1, 0, 0], "v": [0, 0, 1], "normal": [0, 1, 0], "bump": {"amplitude": 1%0400d, "frequency": 1}}' 0 \
  >"$TMP/overflow3.json"
expect_error 3 "^povcodec: $TMP/overflow3.json: byte [0-9]+: \"bump.amplitude\": 10+ is out of range" \
  "$POVCODEC" render "$MIRROR" --truth "$TRUTH" --receiver "$TMP/overflow3.json" --exr "$TMP/o.exr"
[[ -e $TMP/o.exr ]] && fail "an EXR was written for a bad JSON input"

# A size bound read before parsing (1 MiB): /dev/zero and a 4 GB sparse file are refused at once
# (the first was read until memory ran out), a file of exactly 1 MiB is read, one byte more is not.
expect_error 3 "^povcodec: /dev/zero: more than 1 MiB \(1048576 bytes\); a truth file is at most that" \
  timeout 10 "$POVCODEC" stats "$MIRROR" --truth /dev/zero
truncate -s 4G "$TMP/huge.json"
expect_error 3 "^povcodec: $TMP/huge.json: 4294967296 bytes; a receiver file is at most 1 MiB" \
  timeout 10 "$POVCODEC" render "$MIRROR" --truth "$TRUTH" --receiver "$TMP/huge.json" --exr "$TMP/o.exr"
"$PY" -c 'import sys; t = open(sys.argv[1]).read(); open(sys.argv[2], "w").write(t + " " * (1048576 - len(t)))' \
  "$TRUTH" "$TMP/mib.json"
expect 0 "$POVCODEC" stats "$MIRROR" --truth "$TMP/mib.json"
printf ' ' >>"$TMP/mib.json"
expect_error 3 "^povcodec: $TMP/mib.json: 1048577 bytes; a truth file is at most 1 MiB" \
  "$POVCODEC" stats "$MIRROR" --truth "$TMP/mib.json"
# Up to the bound any JSON parses in seconds, 1 MiB of "[{},{},...]" too (with nlohmann's parse
# callback, which json_file.cpp does not use, it takes 270 s).
"$PY" -c 'import sys; open(sys.argv[1], "w").write("[" + "{}," * 349523 + "{}]")' "$TMP/objects.json"
expect_error 3 "^povcodec: $TMP/objects.json: a truth file is a JSON object" \
  timeout 20 "$POVCODEC" stats "$MIRROR" --truth "$TMP/objects.json"
# From a pipe the bound holds as it reads, and a good file still reads.
expect 0 bash -c "\"$POVCODEC\" stats '$MIRROR' --truth <(cat '$TRUTH')"
expect_error 3 "^povcodec: /dev/fd/[0-9]+: more than 1 MiB" \
  bash -c "\"$POVCODEC\" stats '$MIRROR' --truth <(head -c 2000000 /dev/zero)"

# A folder is named as one (it was "not valid JSON ... unexpected end of input").
mkdir "$TMP/folder.json"
expect_error 3 "^povcodec: $TMP/folder.json: is a directory, not a truth file" \
  "$POVCODEC" stats "$MIRROR" --truth "$TMP/folder.json"
expect_error 3 "^povcodec: $TMP/folder.json: is a directory, not a receiver file" \
  "$POVCODEC" render "$MIRROR" --truth "$TRUTH" --receiver "$TMP/folder.json" --exr "$TMP/o.exr"

# Receiver geometry out of range (receiver.h's bounds), the field named; each was accepted and
# rendered 0 lit pixels with exit 0.
receiver() {  # receiver NAME U BUMP: the mirror floor with edge U and bump BUMP
  printf '{"corner": [-4.3, 0, 9.7], "u": %s, "v": [0, 0, -8.4], "normal": [0, 1, 0], "bump": %s}' \
    "$2" "$3" >"$TMP/$1.json"
}
receiver long '[1e200, 0, 0]' '{"amplitude": 0.06, "frequency": 1.25}'
receiver short '[1e-200, 0, 0]' '{"amplitude": 0.06, "frequency": 1.25}'
receiver tall '[4.8, 0, 0]' '{"amplitude": 1e308, "frequency": 1.25}'
receiver fine '[4.8, 0, 0]' '{"amplitude": 0.06, "frequency": 1e300}'
receiver edge '[2e10, 0, 0]' '{"amplitude": 2e10, "frequency": 1e10}'
for bad in 'long:"u" has a component of magnitude 1e\+200; receiver coordinates are at most 2e\+10' \
  'short:"u" is shorter than 1e-10' \
  'tall:"bump.amplitude" is 1e\+308; a bump.s height is at most 2e\+10' \
  'fine:"bump.frequency" is 1e\+300; at most 1e\+10'; do
  expect_error 3 "^povcodec: $TMP/${bad%%:*}.json: ${bad#*:}" "$POVCODEC" render "$MIRROR" \
    --truth "$TRUTH" --receiver "$TMP/${bad%%:*}.json" --size 8x8 --exr "$TMP/o.exr"
done
# At the bounds a receiver is still read (and renders finite numbers: nothing lit there).
expect 0 "$POVCODEC" render "$MIRROR" --truth "$TRUTH" --receiver "$TMP/edge.json" --size 8x8 \
  --exr "$TMP/edge.exr" --format json
contains '"lit_pixels": 0' "$TMP/out"

# Item 5 of the issue, povcodec's side: a kd-tree whose info bytes are all 255 (the patched
# POV-Ray's load_file took it) is reported by info (exit 1) and not searched as a tree by render.
"$PY" - "$MIRROR" "$TMP/info255.ph" <<'PYEOF'
import struct, sys
d = bytearray(open(sys.argv[1], "rb").read())
ns = struct.unpack_from("<i", d, 0)[0]
for i in range(ns): d[4 + 20 * i + 16] = 255
open(sys.argv[2], "wb").write(d)
PYEOF
expect 1 "$POVCODEC" info "$TMP/info255.ph"
contains "kd-tree: NOT as POV-Ray builds it: .* [1-9][0-9]* bad info bytes" "$TMP/out"
expect 0 "$POVCODEC" render "$TMP/info255.ph" --truth "$TRUTH" --receiver "$RECEIVER" --size 16x16 \
  --exr "$TMP/info255.exr"
contains "an exact kd-tree \(the records are not a tree POV-Ray built\)" "$TMP/out"

finish
