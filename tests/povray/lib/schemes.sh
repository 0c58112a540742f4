# The direction_code checks that the 3.7 series (tests/povray/patched_schemes.sh) and the
# master series (tests/povray/master_schemes.sh) share, sourced after the build's helpers (whose
# povray_run it uses).

# The intrinsic means over the sphere (povcodec scheme NAME; README): fs264 0.3019,
# tuned16 0.3007 (3.7 only), oct24 0.0209, legacy with POV-Ray's edge decode 0.9786. The mirror
# scene's photons sample a small part of the sphere: allow 0.02 degrees (legacy: 0.05, oct24:
# 0.005) either way.
declare -A MEAN=([fs264]=0.302 [tuned16]=0.300 [oct24]=0.0209 [legacy]=0.98)
declare -A TOLERANCE=([fs264]=0.02 [tuned16]=0.02 [oct24]=0.005 [legacy]=0.05)
declare -A STORED=([fs264]=fs264-nearest [tuned16]=tuned16 [oct24]=oct12-rtn [legacy]=legacy-edge)
# media.pov with anisotropic scattering (murky Mie, type 3), so media photons' directions count.
MEDIA_DECLARE='#declare ScatteringType = 3;'
# The gathers decode with the map's scheme: the same photons shot with another scheme render
# within a few levels of legacy (only the direction precision differs), while the fs264 map
# with every direction of one section set to code 0 (the south pole; trailer CRCs made to
# match) renders clearly differently: the surface gather (mirror) and the media gather (media)
# use the decoded directions.
MAX_SCHEME_LEVELS=8
# zero_directions IN OUT SECTION: IN (an fs264 map with trailer) with the codes of one section
# set to 0 and the trailer's CRCs recomputed.
zero_directions() {
  "$PY" - "$@" <<'PYEOF'
import struct, sys, zlib
src, dst, section = sys.argv[1:4]
b = bytearray(open(src, "rb").read())
s = struct.unpack_from("<i", b, 0)[0]
m = struct.unpack_from("<i", b, 4 + 20 * s)[0]
first, n = (4, s) if section == "surface" else (8 + 20 * s, m)
for i in range(n):
    r = first + 20 * i
    b[r + 17:r + 20] = b"\0\0\0"
t = len(b) - 32
struct.pack_into("<I", b, t + 20, zlib.crc32(bytes(b[:t])))
struct.pack_into("<I", b, t + 28, zlib.crc32(bytes(b[t:t + 28])))
open(dst, "wb").write(b)
PYEOF
}

# scheme_checks BINARY UNKNOWN CODE...: legacy and each CODE on the mirror and media scenes (the
# map's layout and trailer, povcodec info's scheme, load_file pixel-identical, the mirror's
# stored error against its truth), each CODE's render near legacy's and the zeroed-direction
# controls, "legacy" written out saving the default map, and direction_code "fs265" refused
# with the error UNKNOWN (a pattern) and no map. The shoots stay in $TMP/NAME.CODE.shoot.
scheme_checks() {
  local bin=$1 unknown=$2 code name d map counts surface media trailer want_trailer l extra line mean pair section n maxdiff z
  shift 2
  for code in legacy "$@"; do
    povray_run "$bin" "$TMP/mirror.$code.shoot" "$(scene mirror "$code")" &
    povray_run "$bin" "$TMP/media.$code.shoot" "$(scene media "$code" "$MEDIA_DECLARE")" &
    wait
  done

  for code in legacy "$@"; do
    for name in mirror media; do
      d=$TMP/$name.$code.shoot
      check_rendered "$name $code shoot" "$d" || continue
      map=$d/$name.ph
      checks=$((checks + 1))
      if ! counts=$(map_counts "$map"); then
        fail "$name $code: the saved map is not 8 + 20 bytes a photon (+ a 32-byte trailer): $counts"
        continue
      fi
      read -r surface media trailer <<<"$counts"
      echo "$name $code: $surface surface, $media media photons, $trailer trailer bytes"
      checks=$((checks + 1))
      want_trailer=32
      [[ $code == legacy ]] && want_trailer=0
      [[ $trailer -eq $want_trailer ]] || fail "$name $code: $trailer trailer bytes, expected $want_trailer"
      checks=$((checks + 1))
      [[ $name == mirror || $media -gt 0 ]] || fail "media $code: no media photons"
      expect 0 "$POVCODEC" info "$map"
      if [[ $code == legacy ]]; then
        contains '^  scheme: legacy \(no trailer' "$TMP/out"
      else
        contains "^  scheme: $code \\(from povcodec trailer\\)" "$TMP/out"
      fi
      # load_file: the same picture from the saved map.
      l=$TMP/$name.$code.load
      mkdir -p "$l"
      cp "$map" "$l/"
      extra=
      [[ $name == media ]] && extra=$MEDIA_DECLARE
      povray_run "$bin" "$l" "$(scene "$name" "$code" "$extra")" Declare=LoadMap=1 || true
      check_rendered "$name $code load_file" "$l" && same_pixels "$name $code: load_file render" "$d" "$l"
    done

    # The stored directions against the mirror scene's exact truth.
    expect 0 "$POVCODEC" stats "$TMP/mirror.$code.shoot/mirror.ph" --truth "$SRC/scenes/mirror.truth.json"
    line=$(grep -E "^  stored ${STORED[$code]} +mean" "$TMP/out" || true)
    checks=$((checks + 1))
    if [[ -z $line ]]; then
      fail "mirror $code: stats printed no 'stored ${STORED[$code]}' line: $(head -c 600 "$TMP/out")"
    else
      mean=$(awk '{print $4}' <<<"$line")
      echo "mirror $code: stored error mean $mean deg (intrinsic ${MEAN[$code]}): $line"
      awk -v m="$mean" -v w="${MEAN[$code]}" -v t="${TOLERANCE[$code]}" \
        'BEGIN { exit !(m >= w - t && m <= w + t) }' ||
        fail "mirror $code: stored mean error $mean deg is not within ${TOLERANCE[$code]} of ${MEAN[$code]}"
    fi
  done

  for pair in mirror:surface media:media; do
    name=${pair%%:*} section=${pair#*:}
    extra=
    [[ $name == media ]] && extra=$MEDIA_DECLARE
    for code in "$@"; do
      [[ -s $TMP/$name.$code.shoot/image.ppm && -s $TMP/$name.legacy.shoot/image.ppm ]] || continue
      read -r n maxdiff <<<"$(pixel_diff "$TMP/$name.legacy.shoot" "$TMP/$name.$code.shoot")"
      echo "$name: $code vs legacy: $n of $PIXEL_BYTES channel bytes differ, max $maxdiff levels"
      checks=$((checks + 1))
      [[ $maxdiff -le $MAX_SCHEME_LEVELS ]] ||
        fail "$name: the $code render is up to $maxdiff levels from legacy's (limit $MAX_SCHEME_LEVELS)"
    done
    z=$TMP/$name.zero
    mkdir -p "$z"
    zero_directions "$TMP/$name.fs264.shoot/$name.ph" "$z/$name.ph" "$section"
    povray_run "$bin" "$z" "$(scene "$name" fs264 "$extra")" Declare=LoadMap=1 || true
    if check_rendered "$name: $section directions zeroed" "$z"; then
      control_render "$name: control with the $section codes zeroed" "$TMP/$name.fs264.shoot" "$z" \
        $((MAX_SCHEME_LEVELS + 1))
    fi
  done

  # direction_code "legacy" written out is the default: the same map as a scene without it.
  povray_run "$bin" "$TMP/mirror.default" "$SRC/scenes/mirror.pov" || true
  checks=$((checks + 1))
  cmp -s "$TMP/mirror.default/mirror.ph" "$TMP/mirror.legacy.shoot/mirror.ph" ||
    fail "direction_code \"legacy\" saves another map than the default"

  # An unknown name stops the parse with the choices.
  povray_refuses "direction_code \"fs265\" accepted" "$bin" "$TMP/bogus" "$(scene mirror fs265)"
  contains "$unknown" "$TMP/bogus/log.flat"
  checks=$((checks + 1))
  [[ ! -e $TMP/bogus/mirror.ph ]] || fail "direction_code \"fs265\": a map was saved"
}
