# Issue 18, case by case: nothing lost, no false success, every message true. Outputs, exit
# codes, links, pipes, signals and full disks, on real POV-Ray maps.
source "$SRC/tests/lib.sh"
MAP=$SCENE_MAPS/mirror.ph
MEDIA=$SCENE_MAPS/media.ph
cd "$TMP"
cp "$MAP" m.ph
cp "$MAP" pristine.ph
intact() { cmp -s m.ph pristine.ph || fail "$1: the input map was changed"; }
no_temp() {  # no temporary file left in folder $1
  checks=$((checks + 1))
  if ls -A "$1" | grep -q povcodec; then fail "$2: temporary file left: $(ls -A "$1")"; fi
}
"$POVCODEC" convert m.ph fs.ph --to fs264 -q
"$POVCODEC" convert "$MEDIA" media.fs.ph --to fs264 -q

# 1. Batch: two inputs for one output are refused before any work, a line per clash.
mkdir -p d1 d2 outd
cp "$MAP" d1/x.ph
cp "$MEDIA" d2/x.ph
ln -s ../d1/x.ph d2/y.ph
expect 2 "$POVCODEC" convert d1/x.ph d2/x.ph -o outd --to fs264
contains "^povcodec: d1/x.ph and d2/x.ph would both be written to outd/x.ph \(--keep-paths" "$TMP/err"
[[ -z "$(ls -A outd)" ]] || fail "a refused batch wrote $(ls -A outd)"
expect 2 "$POVCODEC" convert d1/x.ph d2/x.ph d1/x.ph -o outd --to fs264
[[ $(wc -l <"$TMP/err") -eq 2 ]] || fail "two clashes, not two lines: $(cat "$TMP/err")"
expect 2 "$POVCODEC" convert d1/x.ph outd/../d1/x.ph -o outd --to fs264 --keep-paths
contains "d1/x.ph and outd/../d1/x.ph would both be written to outd/d1/x.ph" "$TMP/err"
# An output that is another input (here DIR is the inputs' folder).
cp "$MAP" d1/z.ph
expect 2 "$POVCODEC" convert d2/x.ph d1/x.ph -o d1 --to fs264
contains "^povcodec: d1/x.ph, the output of d2/x.ph, is the input d1/x.ph" "$TMP/err"
cmp -s d1/x.ph "$MAP" || fail "a refused batch changed an input"
# The way out: --keep-paths mirrors each input's folders under DIR.
expect 0 "$POVCODEC" convert d1/x.ph d2/x.ph d2/y.ph -o outd --to fs264 --keep-paths -q
for f in d1/x.ph d2/x.ph d2/y.ph; do
  expect 0 "$POVCODEC" compare "$f" "outd/$f" --max-angle 1.1
done
expect 2 "$POVCODEC" convert ../m.ph -o outd --to fs264 --keep-paths
contains "leaves the current folder" "$TMP/err"

# 2. An image over an input: refused, the map kept (stats --exr, render --exr/--png).
expect_error 3 "^povcodec: m.ph: is the input file m.ph; povcodec never writes over its input" \
  "$POVCODEC" stats m.ph --exr m.ph
intact "stats --exr m.ph"
ln -f m.ph hard.ph
expect 3 "$POVCODEC" stats m.ph --exr hard.ph
intact "stats --exr onto a hard link"
rm hard.ph
RENDER=(render "$SCENE_MAPS/mirror.ph" --truth "$SRC/scenes/mirror.truth.json"
  --receiver "$SRC/scenes/mirror.receiver.json" --size 8x8)
cp "$SCENE_MAPS/mirror.ph" r.ph
RENDER[1]=r.ph
expect 3 "$POVCODEC" "${RENDER[@]}" --exr r.ph
cmp -s r.ph "$MAP" || fail "render --exr replaced its map"
expect 3 "$POVCODEC" "${RENDER[@]}" --exr ok.exr --png r.ph
cmp -s r.ph "$MAP" || fail "render --png replaced its map"
expect 2 "$POVCODEC" "${RENDER[@]}" --exr same.img --png same.img
expect 0 "$POVCODEC" "${RENDER[@]}" --exr ok.exr --png ok.png
[[ -s ok.exr && -s ok.png ]] || fail "render wrote no images"
no_temp . "render"

# 3. OUT '-' that is the input file (>> appends to it): refused by stdout's inode.
set +e
"$POVCODEC" convert m.ph - --to fs264 >>m.ph 2>"$TMP/err"
rc=$?
set -e
checks=$((checks + 1))
[[ $rc -eq 3 ]] || fail "convert m.ph - >> m.ph exited $rc"
intact "convert m.ph - >> m.ph"
contains "\(standard output\): is the input file m.ph" "$TMP/err"

# 4. Links: OUT a symbolic link is written through (the link stays); a mode is kept; -n.
ln -s /proc/self/fd/1 out-link
"$POVCODEC" convert m.ph out-link --to fs264 -q >real.ph || fail "convert through /proc/self/fd/1"
[[ -L out-link ]] || fail "the symbolic link OUT was replaced"
cmp -s real.ph fs.ph || fail "the map did not reach the link's target"
ln -s target.ph dangling.ph
expect 0 "$POVCODEC" convert m.ph dangling.ph --to fs264 -q
[[ -L dangling.ph ]] && cmp -s target.ph fs.ph || fail "a dangling link's target was not created"
cp fs.ph kept.ph
chmod 600 kept.ph
expect 0 "$POVCODEC" convert m.ph kept.ph --to legacy -q
[[ $(stat -c %a kept.ph) == 600 ]] || fail "OUT's mode 600 became $(stat -c %a kept.ph)"
ln kept.ph kept-link.ph
expect 0 "$POVCODEC" convert m.ph kept.ph --to tuned16 -q
cmp -s kept-link.ph kept.ph && fail "--help says a hard link keeps the old map; it changed"
"$POVCODEC" convert --help | grep -q "other hard links" || fail "convert --help does not say what happens to hard links"
cp kept.ph before.ph
expect_error 3 "kept.ph: already exists \(--no-clobber\)" "$POVCODEC" convert m.ph kept.ph --to fs264 --no-clobber
cmp -s kept.ph before.ph || fail "--no-clobber changed OUT"
expect 3 "$POVCODEC" stats m.ph --exr ok.exr -n
expect 0 "$POVCODEC" convert m.ph fresh.ph --to fs264 -n -q
no_temp . "links"

# 5. Signals: the temporary file is removed on SIGINT, SIGTERM, SIGHUP, SIGQUIT; a write past
# `ulimit -f` is an error like any other. The input is a FIFO fed half a map, so the conversion
# is held with its temporary file open when the signal comes.
mkdir sig
for s in INT TERM HUP QUIT; do
  mkfifo sig.fifo
  (head -c 50000 m.ph; sleep 3) >sig.fifo &
  feeder=$!
  # Background jobs of a script start with SIGINT and SIGQUIT ignored: give them back.
  env --default-signal=INT,QUIT "$POVCODEC" convert sig.fifo sig/out.ph --to fs264 2>/dev/null &
  conv=$!
  for _ in $(seq 50); do ls -A sig | grep -q povcodec && break; sleep 0.1; done
  checks=$((checks + 1))
  ls -A sig | grep -q povcodec || fail "SIG$s: no temporary file to remove (test setup)"
  kill -s "$s" "$conv"
  set +e
  wait "$conv"
  rc=$?
  set -e
  [[ $rc -gt 128 ]] || fail "SIG$s: convert exited $rc, not by the signal"
  no_temp sig "SIG$s"
  [[ ! -e sig/out.ph ]] || fail "SIG$s left an OUT"
  kill "$feeder" 2>/dev/null || true
  wait "$feeder" 2>/dev/null || true
  rm -f sig.fifo
done
expect_error 3 "sig/big.ph: cannot write: File too large" bash -c "ulimit -f 20; exec \"$POVCODEC\" convert m.ph sig/big.ph --to fs264"
no_temp sig "ulimit -f"

# 6. Modes in a parallel batch follow the umask: the umask is never read (no thread races for
# it); the kernel applies it to each new file.
mkdir many out6
for i in $(seq 120); do cp m.ph "many/m$i.ph"; done
(umask 022 && "$POVCODEC" convert many/*.ph -o out6 --to fs264 -q -j 8 --no-sync) || fail "batch of 120"
checks=$((checks + 1))
modes=$(stat -c %a out6/* | sort -u | tr '\n' ' ')
[[ $modes == "644 " ]] || fail "umask 022 gave modes $modes"
(umask 077 && "$POVCODEC" convert m.ph out6/private.ph --to fs264 -q)
[[ $(stat -c %a out6/private.ph) == 600 ]] || fail "umask 077 gave $(stat -c %a out6/private.ph)"

# 7. Standard output that did not arrive is exit 3, one line: /dev/full and a full tmpfs.
for cmd in "info m.ph" "info --json m.ph" "stats m.ph --format csv" \
  "compare m.ph fs.ph --max-angle 2" "scheme fs264 --csv" "convert m.ph - --to fs264 -q" "--help"; do
  expect_error 3 "^povcodec: \(standard output\): cannot write: No space left on device(; the output is incomplete)?$" \
    sh -c "\"$POVCODEC\" $cmd >/dev/full"
done
mkdir full
if mount -t tmpfs -o size=64k tmpfs full 2>/dev/null; then
  head -c 60000 /dev/zero >full/filler || true
  expect_error 3 "^povcodec: \(standard output\): cannot write: No space left on device; the output is incomplete" sh -c "\"$POVCODEC\" scheme fs264 --csv >full/x.csv"
  rm -f full/*
  expect_error 3 "cannot write: No space left on device" "$POVCODEC" convert "$MEDIA" full/x.ph --to fs264
  no_temp full "full tmpfs"
  umount full
fi
# A reader that stops early is no error of ours (head closes the pipe).
set +e
"$POVCODEC" scheme fs264 --csv 2>"$TMP/err" | head -1 >/dev/null
rc=${PIPESTATUS[0]}
set -e
checks=$((checks + 1))
[[ $rc -eq 0 || $rc -eq 141 ]] || fail "scheme | head exited $rc"
[[ ! -s "$TMP/err" ]] || fail "scheme | head printed $(cat "$TMP/err")"

# 8. A stream that fails late is visibly broken: an FS264 map on a pipe without --from, and a
# body CRC mismatch, leave output that no reader takes for a map.
"$PY" - "$MEDIA" big.ph <<'PYEOF'
import struct, sys
d = open(sys.argv[1], "rb").read()
s = struct.unpack_from("<i", d, 0)[0]
m = struct.unpack_from("<i", d, 4 + 20 * s)[0]
surf, med = d[4:4 + 20 * s], d[8 + 20 * s:8 + 20 * s + 20 * m]
k = 10  # more records than one chunk (16384)
open(sys.argv[2], "wb").write(struct.pack("<i", s * k) + surf * k + struct.pack("<i", m * k) + med * k)
PYEOF
"$POVCODEC" convert big.ph big.fs.ph --to fs264 -q
set +e
"$POVCODEC" convert - - --to fs264 <big.fs.ph >p.ph 2>"$TMP/err"
rc=$?
set -e
checks=$((checks + 1))
[[ $rc -eq 3 ]] || fail "convert of an FS264 stream without --from exited $rc"
expect 3 "$POVCODEC" info p.ph
contains "truncated" "$TMP/err"
cp big.fs.ph crc.ph
printf '\x01' | dd of=crc.ph bs=1 seek=100 conv=notrunc status=none
set +e
"$POVCODEC" convert - - --to legacy --from fs264 <crc.ph >p2.ph 2>"$TMP/err"
rc=$?
set -e
checks=$((checks + 1))
[[ $rc -eq 3 ]] && grep -q "body CRC mismatch" "$TMP/err" || fail "CRC stream: $rc $(cat "$TMP/err")"
expect 3 "$POVCODEC" info p2.ph
contains "truncated" "$TMP/err"
# A good stream is still whole.
"$POVCODEC" convert - - --to legacy --from fs264 <big.fs.ph >p3.ph || fail "good stream"
expect 0 "$POVCODEC" compare big.ph p3.ph --max-angle 1.1

# 9. No thread can be started (as an unprivileged user with `ulimit -u 1`): the conversion
# still runs (write-behind inline, one batch worker), no crash, no temporary file.
chmod 755 "$TMP"
if id nobody >/dev/null 2>&1 && command -v su >/dev/null &&
  su nobody -s /bin/sh -c "test -x \"$POVCODEC\" && test -x $TMP" 2>/dev/null; then
  mkdir -m 777 nothreads
  cp m.ph nothreads/a.ph
  cp m.ph nothreads/b.ph
  # ASAN_OPTIONS: under AddressSanitizer, LeakSanitizer's exit check needs a thread of its own.
  nothreads="ulimit -u 1; export ASAN_OPTIONS=detect_leaks=0; exec \"$POVCODEC\" convert"
  expect 0 su nobody -s /bin/bash -c "$nothreads $TMP/nothreads/a.ph $TMP/nothreads/o.ph --to fs264"
  mkdir -m 777 nothreads/dir
  expect 0 su nobody -s /bin/bash -c "$nothreads $TMP/nothreads/a.ph $TMP/nothreads/b.ph -o $TMP/nothreads/dir --to fs264 -j 4"
  cmp -s nothreads/o.ph fs.ph || fail "a conversion without threads differs"
  no_temp nothreads "no threads"
else
  echo "case 9 skipped: user nobody cannot run $POVCODEC here"
fi

# 10. compare reads FS264 maps through pipes with --from / --from-a / --from-b and --endian.
expect 0 sh -c "\"$POVCODEC\" compare - fs.ph --from-a fs264 <fs.ph"
expect 0 sh -c "\"$POVCODEC\" compare m.ph - --from-b fs264 --max-angle 1.1 <fs.ph"
expect 0 sh -c "\"$POVCODEC\" compare fs.ph - --from fs264 <fs.ph"
expect_error 3 "pass --from fs264" sh -c "\"$POVCODEC\" compare fs.ph - <fs.ph"
"$POVCODEC" compare --help | grep -q -- "--endian-b" || fail "compare has no --endian-b"

# 11. compare - - is a usage error, not a fault of a valid map.
expect_error 2 "A and B cannot both be standard input" sh -c "\"$POVCODEC\" compare - - <m.ph"

# 12. A map with a trailer on a pipe: the label says where the scheme came from.
"$POVCODEC" convert m.ph leg.ph --to legacy --trailer -q
expect 0 sh -c "\"$POVCODEC\" info - <leg.ph"
contains "scheme: legacy \(from povcodec trailer\)" "$TMP/out"
expect 0 sh -c "\"$POVCODEC\" stats - <leg.ph"
contains "legacy map \(from povcodec trailer\)" "$TMP/out"

# 13. A big-endian map on a pipe: the message names --endian big.
"$PY" - m.ph be.ph <<'PYEOF'
import struct, sys
d = open(sys.argv[1], "rb").read()
s = struct.unpack_from("<i", d, 0)[0]
m = struct.unpack_from("<i", d, 4 + 20 * s)[0]
def rec(r):  # a big-endian machine's record: the three floats swapped, the rest as is
    return b"".join(r[i:i + 4][::-1] for i in range(0, 12, 4)) + r[12:]
body = lambda at, n: b"".join(rec(d[at + 20 * i:at + 20 * i + 20]) for i in range(n))
open(sys.argv[2], "wb").write(struct.pack(">i", s) + body(4, s) + struct.pack(">i", m) + body(8 + 20 * s, m))
PYEOF
expect_error 3 "if this map is big-endian, pass --endian big" sh -c "\"$POVCODEC\" info - <be.ph"
expect 0 sh -c "\"$POVCODEC\" info - --endian big <be.ph"

# 14. OUT names up to the system's limit (255 bytes) work: the temporary name is short.
long=$(printf 'a%.0s' $(seq 252)).ph
expect 0 "$POVCODEC" convert m.ph "$long" --to fs264 -q
cmp -s "$long" fs.ph || fail "255-byte OUT name"
rm -f "$long"

# 15. nan and inf limits are usage errors; all-NaN bounds and undefined codes are said as such.
expect_error 2 "--max-angle" "$POVCODEC" compare m.ph fs.ph --max-angle nan
expect 2 "$POVCODEC" compare m.ph fs.ph --max-angle inf
expect 2 "$POVCODEC" stats m.ph --fail-above max=inf
expect 2 "$POVCODEC" stats m.ph --fail-above max=nan
"$PY" - m.ph nan.ph undef.ph <<'PYEOF'
import struct, sys
d = bytearray(open(sys.argv[1], "rb").read())
s = struct.unpack_from("<i", d, 0)[0]
n = bytearray(d)
for i in range(s):
    struct.pack_into("<f", n, 4 + 20 * i, float("nan"))
open(sys.argv[2], "wb").write(n)
u = bytearray(d)
for i in range(s):  # every theta byte: 256 values, most of them beyond what POV-Ray writes
    u[4 + 20 * i + 18] = i % 256
    u[4 + 20 * i + 19] = (i // 256) % 256
open(sys.argv[3], "wb").write(u)
PYEOF
# No finite location: no widest axis either, so the kd-tree check fails (exit 1) after the report.
expect 1 "$POVCODEC" info nan.ph
contains "bounds: none \(no photon has a finite location\)" "$TMP/out"
expect 1 "$POVCODEC" info --json nan.ph
contains '"bounds_min": null' "$TMP/out"
expect 0 "$POVCODEC" info undef.ph
contains "distinct direction codes: [0-9]+ of 32131 defined \((100|[1-9]?[0-9](\.[0-9]+)?)%\), and [0-9]+ distinct codes POV-Ray never writes" "$TMP/out"
expect 0 "$POVCODEC" stats undef.ph
contains "stored codes: [0-9]+ distinct of 32131 the legacy scheme defines \((100|[1-9]?[0-9])\.[0-9]%; 49\.0% of the 16-bit code space\), and [0-9]+ distinct codes it never writes" "$TMP/out"

# 16. Messages that say what is true.
(cat m.ph; head -c 1000 /dev/zero) >junk.ph
expect_error 3 "1000 bytes after the media section are not a povcodec trailer" sh -c "\"$POVCODEC\" info - <junk.ph"
mkfifo named.fifo
cat fs.ph >named.fifo &
expect_error 3 "^povcodec: named.fifo: .*but named.fifo was read as legacy" "$POVCODEC" info named.fifo
wait
expect_error 3 "\(standard input\): is closed" sh -c "\"$POVCODEC\" info - <&-"
expect_error 3 "\(standard input\): is a directory" sh -c "\"$POVCODEC\" info - <."
expect_error 2 "OUT is an empty name" "$POVCODEC" convert m.ph "" --to fs264
no_temp . "empty OUT"

# The tools' scripts follow the same rule: never over an input, no temporary file left.
if "$PY" -c "import matplotlib" 2>/dev/null; then
  "$POVCODEC" stats m.ph --format csv >s.csv
  cp s.csv s.before
  expect 1 "$PY" "$SRC/tools/stats_chart.py" s.csv -o s.csv
  cmp -s s.csv s.before || fail "stats_chart.py wrote over its input"
  expect 0 "$PY" "$SRC/tools/stats_chart.py" s.csv -o chart.png
  [[ -s chart.png ]] || fail "stats_chart.py wrote no chart"
  no_temp . "stats_chart.py"
fi

intact "the whole test"
finish
