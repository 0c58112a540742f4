# Progress on a terminal, nothing when piped (issue 26, item 5): render shows what it reads and a
# bar over the image's rows on standard error when that is a terminal (a pty here), erased at the
# end, and its standard output is the same table either way; with standard error a pipe or a
# file, no bar and no escape code reach it. A convert batch draws the same bar over its maps, a
# single convert over its photons.
source "$SRC/tests/lib.sh"
MAP=$SCENE_MAPS/mirror.ph
TRUTH=$SRC/scenes/mirror.truth.json
RECEIVER=$SRC/scenes/mirror.receiver.json

# on_tty OUT ERR CMD...: runs CMD with standard error on a pseudo-terminal (its bytes into ERR),
# standard output into OUT; exits with CMD's exit code.
on_tty() {
  "$PY" - "$@" <<'PYEOF'
import os, pty, subprocess, sys
out, err, cmd = sys.argv[1], sys.argv[2], sys.argv[3:]
master, slave = pty.openpty()
with open(out, "wb") as o:
    p = subprocess.Popen(cmd, stdout=o, stderr=slave)
os.close(slave)
got = b""
while True:
    try:
        chunk = os.read(master, 4096)
    except OSError:  # EIO: the child closed its end
        break
    if not chunk:
        break
    got += chunk
open(err, "wb").write(got)
sys.exit(p.wait())
PYEOF
}

render=("$POVCODEC" render "$MAP" --truth "$TRUTH" --receiver "$RECEIVER" --size 40x60)
on_tty "$TMP/tty.out" "$TMP/tty.err" "${render[@]}" --exr "$TMP/tty.exr" ||
  fail "render on a terminal exited $?"
checks=$((checks + 1))
grep -qa "povcodec: reading $MAP" "$TMP/tty.err" || fail "render on a tty: no 'reading' line: $(tr '\r\033' '|~' <"$TMP/tty.err" | head -c 300)"
checks=$((checks + 1))
grep -qa "60/60 rows" "$TMP/tty.err" || fail "render on a tty: no bar reaching 60/60 rows"
checks=$((checks + 1))
# Erased at the end: the last bytes are the erase-line code, nothing left on the line.
[[ $(tail -c 4 "$TMP/tty.err" | od -An -tx1 | tr -d ' \n') == 0d1b5b4b ]] ||
  fail "render on a tty: the bar is not erased at the end"

expect 0 "${render[@]}" --exr "$TMP/pipe.exr"
checks=$((checks + 1))
grep -qa $'\033' "$TMP/err" && fail "render with stderr a file: escape codes in it"
checks=$((checks + 1))
grep -qa "rows" "$TMP/err" && fail "render with stderr a file: a progress bar in it"
checks=$((checks + 1))
cmp -s "$TMP/out" "$TMP/tty.out" || fail "render's table differs between a terminal and a file"

# A convert batch: the bar on a terminal, the report lines as they are; none of it piped.
mkdir -p "$TMP/in"
for i in 1 2 3; do cp "$MAP" "$TMP/in/m$i.ph"; done
on_tty "$TMP/c.out" "$TMP/c.err" "$POVCODEC" convert --to fs264 -o "$TMP/o1" "$TMP"/in/m*.ph ||
  fail "convert batch on a terminal exited $?"
checks=$((checks + 1))
grep -qa "3/3" "$TMP/c.err" || fail "convert batch on a tty: no bar reaching 3/3"
checks=$((checks + 1))
[[ $(grep -ac "m[123].ph -> " "$TMP/c.err") -eq 3 ]] || fail "convert batch on a tty: not three report lines"
expect 0 "$POVCODEC" convert --to fs264 -o "$TMP/o2" "$TMP"/in/m*.ph
checks=$((checks + 1))
grep -qa $'\033' "$TMP/err" && fail "convert batch with stderr a file: escape codes in it"

# One map: a bar over its photons, erased before the report line; piped, none.
on_tty "$TMP/s.out" "$TMP/s.err" "$POVCODEC" convert "$MAP" "$TMP/s.ph" --to fs264 ||
  fail "convert on a terminal exited $?"
checks=$((checks + 1))
grep -qaE '\] ([0-9]+)/\1 photons' "$TMP/s.err" || fail "convert on a tty: no bar reaching all photons: $(tr '\r\033' '|~' <"$TMP/s.err" | head -c 300)"
checks=$((checks + 1))
grep -qa "mirror.ph -> $TMP/s.ph" "$TMP/s.err" || fail "convert on a tty: no report line"
expect 0 "$POVCODEC" convert "$MAP" "$TMP/s2.ph" --to fs264
checks=$((checks + 1))
grep -qa $'\033' "$TMP/err" && fail "convert with stderr a file: escape codes in it"
checks=$((checks + 1))
cmp -s "$TMP/s.ph" "$TMP/s2.ph" || fail "convert on a terminal wrote another map than piped"
finish
