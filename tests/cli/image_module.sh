# The image libraries (OpenEXR, libpng, Cairo and their chains) are a module the executable loads
# only when a command writes an image (src/image/image_codecs.h): the commands that write none do
# not pay for loading them at every start. Without the module those commands still work, and an
# image is refused in one line naming where the module was looked for.
source "$SRC/tests/lib.sh"
MAP=$SCENE_MAPS/mirror.ph

needed=$(readelf -d "$POVCODEC" | grep NEEDED)
for lib in OpenEXR Imath png cairo fontconfig X11; do
  checks=$((checks + 1))
  grep -qi "$lib" <<<"$needed" && fail "povcodec links $lib at start: $(grep -i "$lib" <<<"$needed")"
done
module=$(dirname "$POVCODEC")/lib/povcodec/povcodec-image.so
[[ -f $module ]] || fail "no image module at $module"
readelf -d "$module" | grep NEEDED | grep -qi OpenEXR || fail "the module does not link OpenEXR"

# Loaded when an image is written: the EXR and the PNG come out.
expect 0 "$POVCODEC" scheme fs264 --exr "$TMP/fs.exr" --exr-height 32
[[ $(od -An -tx1 -N4 "$TMP/fs.exr" | tr -d ' ') == 762f3101 ]] || fail "not an EXR file"
# Not loaded otherwise (the dynamic loader's own list of what it opened).
LD_DEBUG=files "$POVCODEC" info "$MAP" >/dev/null 2>"$TMP/ld.txt"
checks=$((checks + 1))
grep -q "povcodec-image\|libOpenEXR\|libcairo" "$TMP/ld.txt" && fail "info loaded the image libraries"
LD_DEBUG=files "$POVCODEC" scheme fs264 --exr "$TMP/fs2.exr" --exr-height 32 >/dev/null 2>"$TMP/ld.txt"
checks=$((checks + 1))
grep -q "povcodec-image.so" "$TMP/ld.txt" || fail "scheme --exr did not load the module"

# An executable without its module: every other command works; an image is one line, exit 3.
mkdir -p "$TMP/bare"
cp "$POVCODEC" "$TMP/bare/povcodec"
expect 0 "$TMP/bare/povcodec" info "$MAP"
expect 0 "$TMP/bare/povcodec" convert "$MAP" "$TMP/o.ph" --to fs264
expect_error 3 "^povcodec: $TMP/bare/lib/povcodec/povcodec-image.so: image module not found \(nor $TMP/bare/../lib/povcodec/povcodec-image.so\): povcodec writes no EXR or PNG without it; reinstall$" \
  "$TMP/bare/povcodec" scheme fs264 --exr "$TMP/bare.exr" --exr-height 32
[[ ! -e $TMP/bare.exr ]] || fail "an image was written without the module"
# A file in the module's place that is no module: refused the same way.
mkdir -p "$TMP/bare/lib/povcodec"
echo "not a module" >"$TMP/bare/lib/povcodec/povcodec-image.so"
expect_error 3 "^povcodec: $TMP/bare/lib/povcodec/povcodec-image.so: cannot load the image module: " \
  "$TMP/bare/povcodec" scheme fs264 --exr "$TMP/bare.exr" --exr-height 32
finish
