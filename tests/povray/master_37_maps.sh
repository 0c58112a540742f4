# Maps between the two patched POV-Rays: a map saved by the patched 3.7 (tools/povray/, linked
# to povcodec) loads in patched master (tools/povray/master/, its own codec) and the reverse,
# for each scheme both have, with no error or warning, and decodes right: the render from the
# fs264 or oct24 map is within a few levels of the render from the same binary's legacy map of
# the same scene (3.7 and 3.8 shoot other photons, so maps of one binary are compared in the
# other). Skipped (77) without $PATCHED_POVRAY (the 3.7 one) or the master builds.
source "$SRC/tests/lib.sh"
source "$SRC/tools/povray/master/test_lib.sh"
if [[ -z $PATCHED_POVRAY_37 ]]; then
  echo "skipped: no patched POV-Ray 3.7 (export PATCHED_POVRAY=\$(tools/dev.sh povray | tail -n 1))"
  exit 77
fi
[[ -x $PATCHED_POVRAY_37 ]] || { echo "FAIL: PATCHED_POVRAY=$PATCHED_POVRAY_37 is not executable" >&2; exit 1; }
MAX_SCHEME_LEVELS=8

# shoot WHO CODE: the mirror scene shot by WHO (37 or master) with CODE, into $TMP/WHO.CODE.
shoot() {
  if [[ $1 == 37 ]]; then
    povray_run_37 "$PATCHED_POVRAY_37" "$TMP/$1.$2" "$(scene mirror "$2")" || true
  else
    povray_run "$POVRAY_MASTER_PATCHED" "$TMP/$1.$2" "$(scene mirror "$2")" || true
  fi
}
# load WHO MAP DIR: WHO renders the mirror scene from MAP (load_file, no direction_code).
load() {
  mkdir -p "$3"
  cp "$2" "$3/mirror.ph"
  if [[ $1 == 37 ]]; then
    povray_run_37 "$PATCHED_POVRAY_37" "$3" "$SRC/scenes/mirror.pov" Declare=LoadMap=1 || true
  else
    povray_run "$POVRAY_MASTER_PATCHED" "$3" "$SRC/scenes/mirror.pov" Declare=LoadMap=1 || true
  fi
}

for who in 37 master; do
  for code in legacy fs264 oct24; do shoot "$who" "$code" & done
  wait
done
for pair in 37:master master:37; do
  from=${pair%%:*} to=${pair#*:}
  for code in legacy fs264 oct24; do
    check_rendered "mirror $code shot by $from" "$TMP/$from.$code" || continue
    expect 0 "$POVCODEC" info "$TMP/$from.$code/mirror.ph"
    load "$to" "$TMP/$from.$code/mirror.ph" "$TMP/$from-in-$to.$code"
    d=$TMP/$from-in-$to.$code
    check_rendered "$from's $code map in $to" "$d" || continue
    flat_log "$d"
    checks=$((checks + 1))
    if grep -Eq 'Cannot load|Could not load|holds direction_code' "$d/log.flat"; then
      fail "$from's $code map in $to: $(grep -Eo '(Cannot|Could not) load.{0,160}|Photon map .{0,120}' "$d/log.flat" | head -n 1)"
    fi
  done
  for code in fs264 oct24; do
    [[ -s $TMP/$from-in-$to.$code/image.ppm && -s $TMP/$from-in-$to.legacy/image.ppm ]] || continue
    read -r n maxdiff <<<"$(pixel_diff "$TMP/$from-in-$to.legacy" "$TMP/$from-in-$to.$code")"
    echo "$from's maps in $to: $code vs legacy: $n of $PIXEL_BYTES channel bytes differ, max $maxdiff levels"
    checks=$((checks + 1))
    [[ $maxdiff -le $MAX_SCHEME_LEVELS ]] ||
      fail "$from's $code map renders in $to up to $maxdiff levels from its legacy map (limit $MAX_SCHEME_LEVELS)"
  done
done

finish
