# Helpers for the tests of the patched POV-Ray (tools/povray/, README "FS264 in POV-Ray"),
# sourced after tests/lib.sh. $PATCHED_POVRAY is the binary `tools/dev.sh povray` printed;
# tools/dev.sh test passes it to CMake (-DPOVCODEC_PATCHED_POVRAY=...). Without it these tests
# report themselves skipped (exit 77), never passed.
if [[ -z ${PATCHED_POVRAY:-} ]]; then
  echo "skipped: no patched POV-Ray (configure with -DPOVCODEC_PATCHED_POVRAY=\$(tools/dev.sh povray | tail -n 1))"
  exit 77
fi
[[ -x $PATCHED_POVRAY ]] || { echo "FAIL: PATCHED_POVRAY=$PATCHED_POVRAY is not executable" >&2; exit 1; }
STOCK_POVRAY=${POVRAY:-povray}
W=64 H=48
PIXEL_BYTES=$((W * H * 3))

# scene NAME [CODE [DECLARATIONS]]: writes $TMP/NAME.CODE.pov, which includes scenes/NAME.pov
# with `direction_code CODE` (the scenes' DirectionCode hook; none: the scene as it is, legacy)
# and further #declare lines. Prints its path.
scene() {
  local name=$1 code=${2:-} extra=${3:-} file
  file=$TMP/$name.${code:-default}.pov
  {
    [[ -n $code ]] && printf '#declare DirectionCode = "%s";\n' "$code"
    [[ -n $extra ]] && printf '%s\n' "$extra"
    printf '#include "%s"\n' "$SRC/scenes/$name.pov"
  } >"$file"
  echo "$file"
}

# povray_run BINARY DIR SCENE.pov [ARGS...]: renders SCENE in DIR at W x H into DIR/image.ppm,
# log in DIR/log, no user or system configuration (as tests/render_scenes.sh). The scene's
# map (save_file or load_file MapFile) is relative to DIR. Returns POV-Ray's exit code.
povray_run() {
  local bin=$1 dir=$2 pov=$3
  shift 3
  mkdir -p "$dir/.povray/3.7"
  : >"$dir/.povray/3.7/povray.conf"
  printf '%s\n' Display=Off Verbose=Off Pause_When_Done=Off >"$dir/render.ini"
  (cd "$dir" && HOME="$dir" POVINI="$dir/render.ini" "$bin" "+I$pov" +Oimage.ppm +W$W +H$H +Q9 -A -D \
     +FP "$@" >log 2>&1)
}

# pixels DIR: the image's pixel bytes (a PPM's header holds the render date).
pixels() { tail -c "$PIXEL_BYTES" "$1/image.ppm"; }

# pixel_diff A B: "DIFFERING_BYTES MAX_ABS_DIFF" of two renders' pixels (DIRs).
pixel_diff() {
  "$PY" - <(pixels "$1") <(pixels "$2") <<'PYEOF'
import sys
a, b = (open(p, "rb").read() for p in sys.argv[1:3])
assert len(a) == len(b), "pixel buffers differ in size"
d = [abs(x - y) for x, y in zip(a, b)]
print(sum(1 for v in d if v), max(d))
PYEOF
}

# control_render WHAT A B MIN: a control render (DIR B, made to be wrong) differs from A by MIN
# levels or more in some channel byte, else the check it guards is blind (a check). Prints
# "WHAT: N channel bytes differ, max M levels".
control_render() {
  local what=$1 min=$4 n maxdiff
  read -r n maxdiff <<<"$(pixel_diff "$2" "$3")"
  echo "$what: $n channel bytes differ, max $maxdiff levels"
  checks=$((checks + 1))
  [[ $maxdiff -ge $min ]] ||
    fail "$what: only $maxdiff levels off (at least $min expected): the control is blind"
}

# check_rendered WHAT DIR: POV-Ray succeeded in DIR (a check).
check_rendered() {
  checks=$((checks + 1))
  if [[ ! -s $2/image.ppm ]] || [[ $(stat -c %s "$2/image.ppm") -lt $PIXEL_BYTES ]]; then
    fail "$1: no image; last lines of the log: $(tail -n 5 "$2/log" 2>/dev/null)"
    return 1
  fi
}

# same_pixels WHAT A B: the two renders have identical pixels (a check).
same_pixels() {
  checks=$((checks + 1))
  if cmp -s <(pixels "$2") <(pixels "$3"); then
    echo "$1: pixel-identical"
  else
    fail "$1: pixels differ (differing bytes, max difference: $(pixel_diff "$2" "$3"))"
  fi
}

# map_counts MAP: "SURFACE MEDIA TRAILER_BYTES" of a map whose sizes add up, else fails.
map_counts() {
  "$PY" - "$1" <<'PYEOF'
import struct, sys
b = open(sys.argv[1], "rb").read()
s = struct.unpack_from("<i", b, 0)[0]
m = struct.unpack_from("<i", b, 4 + 20 * s)[0]
rest = len(b) - (8 + 20 * (s + m))
assert rest in (0, 32), "sizes do not add up: %d bytes after the media section" % rest
print(s, m, rest)
PYEOF
}

# flat_log DIR: DIR/log as one line, whitespace runs as one space (POV-Ray wraps its messages
# at 80 columns), written to DIR/log.flat.
# POV-Ray's console cuts a long message into lines of exactly 80 characters, inside words too
# (where depends on the scene's path): those lines are joined to the next as they were, the
# rest of the line breaks and runs of spaces become one space.
flat_log() {
  awk '{ if (length($0) == 80) printf "%s", $0; else print }' "$1/log" | tr -s ' \n' '  ' >"$1/log.flat"
}

# povray_refuses WHAT BINARY DIR SCENE.pov [ARGS...]: povray_run that must fail: a non-zero
# exit (a check, its code in $code), the log flattened (flat_log DIR).
povray_refuses() {
  local what=$1
  shift
  set +e
  povray_run "$@"
  code=$?
  set -e
  checks=$((checks + 1))
  [[ $code -ne 0 ]] || fail "$what: exit 0"
  flat_log "$2"
}
