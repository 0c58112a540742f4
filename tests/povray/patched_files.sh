# The patched POV-Ray's photon files (patches 0009-0011): what issue 27 reproduced on the earlier
# series, each as a case.
#  save: past `ulimit -f` an error and the old map kept; SIGKILL while the map is being written
#    leaves the old map or the new one; save_file and save_exact naming one file (path, ./path,
#    symbolic link, hard link) are a parse error.
#  load: from a pipe (/dev/fd/N) and from a FIFO with a writer as from the file; a FIFO without
#    a writer does not hang (SIGTERM ends the wait); the map is opened once, so what is checked is
#    what is loaded, and a map renamed over the path while loading renders as one of the two
#    maps, never a mix; info bytes above 2 and a NaN location are refused in one line.
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"

mirror=$SRC/scenes/mirror.pov
# hooked DECLARATION...: a wrapper of the mirror scene with these #declare lines, its own hooks
# (not the Photon_* options, so that every case also runs on the earlier series); prints its path.
hooked() {
  local f
  f=$(mktemp "$TMP/mirror.XXXXXX.pov")
  { printf '%s\n' "$@"; printf '#include "%s"\n' "$mirror"; } >"$f"
  echo "$f"
}
load() { hooked '#declare LoadMap = 1;' "#declare MapFile = \"$1\";"; }
exact() { hooked "#declare ExactFile = \"$1\";"; }
# in_dir DIR CMD...: CMD in DIR with the configuration povray_run uses, output in DIR/log; CMD
# replaces the subshell, so `(in_dir ...) &` gives CMD's own process id in $!.
in_dir() {
  local d=$1
  shift
  mkdir -p "$d/.povray/3.7"
  : >"$d/.povray/3.7/povray.conf"
  printf '%s\n' Display=Off Verbose=Off Pause_When_Done=Off >"$d/render.ini"
  cd "$d" && HOME="$d" POVINI="$d/render.ini" exec "$@" >log 2>&1
}
povray_run "$PATCHED_POVRAY" "$TMP/old" "$mirror" Declare=PhotonCount=4000 || true
check_rendered "small shoot" "$TMP/old" || { finish; exit 1; }
old=$TMP/old/mirror.ph
povray_run "$PATCHED_POVRAY" "$TMP/ref" "$mirror" || true
check_rendered "reference shoot" "$TMP/ref" || { finish; exit 1; }
ref=$TMP/ref/mirror.ph

# --- save: ulimit -f ------------------------------------------------------------------------
d=$TMP/ulimit
mkdir -p "$d"
cp "$old" "$d/mirror.ph"
set +e
(ulimit -f 40 && povray_run "$PATCHED_POVRAY" "$d" "$mirror")
code=$?
set -e
checks=$((checks + 1))
[[ $code -ne 0 ]] || fail "save past ulimit -f 40: exit 0"
flat_log "$d"
contains "Cannot save photon map: mirror.ph: cannot write: File too large" "$d/log.flat"
checks=$((checks + 1))
cmp -s "$d/mirror.ph" "$old" || fail "ulimit -f: the old map was changed ($(stat -c %s "$d/mirror.ph") bytes)"

# --- save: SIGKILL while the map is written ---------------------------------------------------
# A large map (about 1.1 MB); the kill comes as soon as the save has begun: a temporary file in
# the folder or the target changed.
for round in 1 2 3; do
  d=$TMP/kill.$round
  mkdir -p "$d"
  cp "$old" "$d/mirror.ph"
  before=$(stat -c %Y.%s "$d/mirror.ph")
  (in_dir "$d" "$PATCHED_POVRAY" "+I$mirror" +Oimage.ppm +W16 +H12 -D +FP Declare=PhotonCount=150000) &
  pid=$!
  for _ in $(seq 1 20000); do
    if compgen -G "$d/.povcodec-*" >/dev/null || [[ $(stat -c %Y.%s "$d/mirror.ph" 2>/dev/null) != "$before" ]]; then
      break
    fi
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.002
  done
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  checks=$((checks + 1))
  if ! cmp -s "$d/mirror.ph" "$old"; then
    [[ $(map_counts "$d/mirror.ph" 2>/dev/null) ]] ||
      fail "SIGKILL during the save (round $round): neither the old map nor a whole one ($(stat -c %s "$d/mirror.ph") bytes)"
  fi
done

# --- save: save_file and save_exact naming one file ------------------------------------------
d=$TMP/same
mkdir -p "$d"
cp "$old" "$d/mirror.ph"
ln -s mirror.ph "$d/link.ph"
ln "$d/mirror.ph" "$d/hard.ph"
for exact in mirror.ph ./mirror.ph link.ph hard.ph; do
  povray_refuses "save_file mirror.ph with save_exact $exact" "$PATCHED_POVRAY" "$d" "$(exact "$exact")"
  contains "save_file \"mirror.ph\" and save_exact \"$exact\" name the same file" "$d/log.flat"
  checks=$((checks + 1))
  cmp -s "$d/mirror.ph" "$old" || fail "save_exact $exact: the map was changed"
done
# ... and in the scene itself (mirror.pov's ExactFile hook), before any photon is shot.
povray_refuses "save_file and save_exact \"mirror.ph\" in the scene" "$PATCHED_POVRAY" "$d" \
  "$(scene mirror '' '#declare ExactFile = "mirror.ph";')"
contains 'Parse Error: save_file "mirror.ph" and save_exact "mirror.ph" name the same file' "$d/log.flat"

# --- load: pipes and FIFOs ------------------------------------------------------------------
povray_run "$PATCHED_POVRAY" "$TMP/file" "$(load "$ref")" || true
check_rendered "load from the file" "$TMP/file" || true
povray_run "$PATCHED_POVRAY" "$TMP/pipe" "$(load /dev/fd/7)" 7< <(cat "$ref") || true
check_rendered "load from /dev/fd/7 (a pipe)" "$TMP/pipe" && same_pixels "pipe and file" "$TMP/file" "$TMP/pipe"
mkfifo "$TMP/fifo"
cat "$ref" >"$TMP/fifo" &
writer=$!
(in_dir "$TMP/fifo.load" timeout 60 "$PATCHED_POVRAY" "+I$(load "$TMP/fifo")" +Oimage.ppm +W$W +H$H +Q9 -A -D +FP) ||
  true
wait "$writer" 2>/dev/null || true
check_rendered "load from a FIFO with a writer" "$TMP/fifo.load" && same_pixels "FIFO and file" "$TMP/file" "$TMP/fifo.load"

# A FIFO nobody writes: SIGTERM ends the wait.
d=$TMP/fifo.none
mkfifo "$TMP/fifo2"
(in_dir "$d" "$PATCHED_POVRAY" "+I$(load "$TMP/fifo2")" +Oimage.ppm +W16 +H12 -D +FP) &
pid=$!
sleep 3
kill -TERM "$pid" 2>/dev/null || true
ended=
for _ in $(seq 1 100); do
  kill -0 "$pid" 2>/dev/null || { ended=1; break; }
  sleep 0.1
done
checks=$((checks + 1))
if [[ -z $ended ]]; then
  fail "a FIFO without a writer: still waiting 10 s after SIGTERM"
  kill -KILL "$pid" 2>/dev/null || true
fi
set +e
wait "$pid" 2>/dev/null
code=$?
set -e
checks=$((checks + 1))
[[ $code -ne 0 ]] || fail "a FIFO without a writer, SIGTERM: exit 0"

# --- load: opened once ------------------------------------------------------------------------
d=$TMP/once
(in_dir "$d" strace -f -qq -e trace=open,openat -o "$TMP/strace.log" "$PATCHED_POVRAY" "+I$(load "$ref")" +Oimage.ppm \
  +W$W +H$H +Q9 -A -D +FP) || true
check_rendered "load under strace" "$d" && {
  checks=$((checks + 1))
  opens=$(grep -c "\"$ref\"" "$TMP/strace.log" || true)
  [[ $opens -eq 1 ]] || fail "the map was opened $opens times: $(grep "\"$ref\"" "$TMP/strace.log" | head -n 3)"
}

# A map renamed over the path during the load (an fs264 map over a large legacy one): the render
# is that of one of them.
povray_run "$PATCHED_POVRAY" "$TMP/big" "$mirror" Declare=PhotonCount=400000 +W16 +H12 || true
povray_run "$PATCHED_POVRAY" "$TMP/big.fs264" "$(scene mirror fs264)" +W16 +H12 || true
big=$TMP/big/mirror.ph small=$TMP/big.fs264/mirror.ph
for m in "$big" "$small"; do
  povray_run "$PATCHED_POVRAY" "$TMP/ref.$(basename "$(dirname "$m")")" "$(load "$m")" +W16 +H12 || true
done
for round in 1 2 3 4; do
  d=$TMP/race.$round
  mkdir -p "$d"
  cp "$big" "$d/map.ph"
  cp "$small" "$d/next.ph"
  (sleep "0.$((round * 2))" && mv "$d/next.ph" "$d/map.ph") &
  mover=$!
  povray_run "$PATCHED_POVRAY" "$d" "$(load "$d/map.ph")" +W16 +H12 || true
  wait "$mover" || true
  checks=$((checks + 1))
  if ! cmp -s <(tail -c 576 "$d/image.ppm") <(tail -c 576 "$TMP/ref.big/image.ppm") &&
     ! cmp -s <(tail -c 576 "$d/image.ppm") <(tail -c 576 "$TMP/ref.big.fs264/image.ppm"); then
    fail "a map renamed over the path while loading (round $round): the render is neither map's"
  fi
done

# --- load: info bytes and locations -----------------------------------------------------------
# bad MAP OUT KIND: info bytes 255 in every record, or a NaN x in record 7.
bad() {
  "$PY" - "$@" <<'PYEOF'
import struct, sys
src, dst, kind = sys.argv[1:4]
b = bytearray(open(src, "rb").read())
n = struct.unpack_from("<i", b, 0)[0]
if kind == "info":
    for i in range(n): b[4 + 20 * i + 16] = 255
else:
    struct.pack_into("<f", b, 4 + 20 * 7, float("nan"))
open(dst, "wb").write(b)
PYEOF
}
declare -A SAYS=([info]="surface kd-tree not as POV-Ray builds it: [0-9]+ bad info bytes"
                 [nan]="1 surface photons with a NaN or infinite location")
for kind in info nan; do
  d=$TMP/bad.$kind
  mkdir -p "$d"
  bad "$ref" "$d/bad.ph" "$kind"
  povray_refuses "$kind: a bad map loaded" "$PATCHED_POVRAY" "$d" "$(load bad.ph)"
  contains "Cannot load photon map: bad.ph: ${SAYS[$kind]}" "$d/log.flat"
  checks=$((checks + 1))
  [[ -s $d/image.ppm ]] && fail "$kind: an image was rendered from the bad map"
done

finish
