# povcodec render checked against the real renderer (README, "render": "Checked against
# POV-Ray"). Per scene, one shoot with save_exact; the legacy map, its fs264 conversion (convert
# --exact) and the exact directions (load_exact) each rendered by the patched POV-Ray as the
# receiver seen straight down (an orthographic camera on the receiver rectangle, the bump field
# as a function normal, photon light only: pigment 1, diffuse 1, no ambient, no light source;
# +WT1, linear OpenEXR +FE, the gather radius povcodec chose); povcodec render of the same map at
# the same size; render_compare per pixel. Three cases: mirror on scenes/mirror.receiver.json
# (bumped: the layer normal matters; every photon arrives at n.d >= 0.35, so the 0.1 clamp never
# acts), the same bumped 2.5 times as steeply (photons from behind the bumps: the back-side
# cutoff decides pixels), and grazing on a flat 4.8 x 8.4 rectangle by the mirror, where most
# photons arrive below n.d = 0.1: the clamp sets the brightness and legacy's error shows.
#
# Tolerances, from what was measured (README): with the map's own tree povcodec gave POV-Ray's
# pixels to the precision of POV-Ray's file, OpenEXR half (2^-11 relative a pixel): on mirror
# RMSE 0.027% of the mean at 48x84 and at 64x112, mean ratio 1.00000 to 1e-5, max 0.23-0.37%,
# single pixels (in the exact render at 48x84 one at 0.36%, the next at 0.16%: there a change of
# 1e-5 in the layer normal, which POV-Ray takes by finite differences, swaps one of the 100
# photons, as the gather's flattened distance depends on it). Limits: RMSE 0.06% (twice the
# half-precision floor), mean ratio within 1e-4, max 1.5% (a few such swaps). The exact tree (--gather-tree exact) was off by 0.13% RMSE and
# 6.6% max at 48x84 on mirror, 0.75% and 16% on grazing, so it must fail them. Checked by hand
# that the test fails with the clamp at 0.2 instead of 0.1 (grazing: mean ratio 0.59) and with
# the back-side cutoff removed (the steep floor: 0.55% RMSE). Grazing measured 0.03% RMSE,
# 0.39% max; the steep floor 0.03%, 0.19%. RENDER_SIZE=WxH overrides the size (default 48x84,
# the receiver's 4.8 x 8.4 in square pixels).
source "$SRC/tests/lib.sh"
source "$SRC/tests/povray/lib/patched_povray.sh"
COMPARE=$(dirname "$POVCODEC")/tests/render_compare
[[ -x $COMPARE ]] || { echo "FAIL: no $COMPARE (build the tests)" >&2; exit 1; }
size=${RENDER_SIZE:-48x84}
W=${size%x*} H=${size#*x}

# The receiver as a POV-Ray scene (view.py RECEIVER MAP > view.pov). Bump h = A sin(2 pi F s)
# sin(2 pi F t) (receiver.h) as the function pattern 0.5 + 0.4 h / A with bump_size 18.75 A:
# POV-Ray's function normal adds -bump_size / 7.5 x the pattern's gradient to the normal
# (Perturb_Normal: 4 samples at `accuracy` on a tetrahedron, amount -5 x 0.02 / accuracy; the
# samples' outer products sum to 4/3), here -grad h as receiver.h's N. The finite difference's
# error grows with `accuracy` (mirror, 64x112: RMSE 0.40% at 1e-3, 0.05% at 1e-4, 0.027% at
# 1e-5, 0.039% at 1e-6 where double rounding starts): 1e-5.
cat >"$TMP/view.py" <<'PYEOF'
import json, math, sys
r = json.load(open(sys.argv[1]))
c, u, v, n = (r[k] for k in ("corner", "u", "v", "normal"))
unit = lambda a: [x / math.sqrt(sum(y * y for y in a)) for x in a]
vec = lambda a: "<%.17g, %.17g, %.17g>" % tuple(a)
un, vn, nn = unit(u), unit(v), unit(n)
centre = [c[i] + u[i] / 2 + v[i] / 2 for i in range(3)]
print('#version 3.7;')
print('#ifndef (MapFile) #declare MapFile = "%s"; #end' % sys.argv[2])
print('global_settings { assumed_gamma 1.0 ambient_light 0 photons { count 1 load_file MapFile')
print('  radius Radius #ifdef (LoadExact) load_exact LoadExact #end } }')
print('camera { orthographic location %s direction %s right %s up %s }' % (
    vec([centre[i] + nn[i] for i in range(3)]), vec([-x for x in nn]), vec(u), vec([-x for x in v])))
print('plane { %s, %.17g pigment { rgb 1 } finish { ambient 0 emission 0 diffuse 1 }' % (
    vec(nn), sum(nn[i] * c[i] for i in range(3))))
b = r.get("bump")
if b and b["amplitude"] != 0:
    a, w = b["amplitude"], 2 * math.pi * b["frequency"]
    st = ["((x - %.17g) * %.17g + (y - %.17g) * %.17g + (z - %.17g) * %.17g)" % sum(
        ((c[i], e[i]) for i in range(3)), ()) for e in (un, vn)]
    print('  normal { function { 0.5 + 0.4 * sin(%.17g * %s) * sin(%.17g * %s) } bump_size %.17g accuracy 1e-5 }' % (
        w, st[0], w, st[1], 18.75 * a))
print('}')
PYEOF

# compare ARGS... : render_compare's key=value line in $TMP/out, also logged.
compare() {
  expect 0 "$COMPARE" "$@"
  echo "$label: render_compare ${*##*/}: $(cat "$TMP/out")"
}
# holds WHAT EXPRESSION: a check on the last line's values (awk, keys as variables).
holds() {
  checks=$((checks + 1))
  local vars=() kv
  for kv in $(cat "$TMP/out"); do vars+=(-v "$kv"); done
  awk "${vars[@]}" "BEGIN { exit !($2) }" || fail "$label: $1: not ($2): $(cat "$TMP/out")"
}
agrees() { holds "$1" 'mean_ratio > 0.9999 && mean_ratio < 1.0001 && rmse_rel <= 0.0006 && max_rel <= 0.015'; }

# check_scene LABEL NAME RECEIVER: everything above for scenes/NAME.pov, in $TMP/LABEL.
check_scene() {
  label=$1
  local name=$2 receiver=$3 d=$TMP/$1 radius pair
  mkdir -p "$d"
  povray_run "$PATCHED_POVRAY" "$d" "$(scene "$name" "" "#declare ExactFile = \"$name.exact\";")" +WT1 ||
    fail "$label: the shoot failed: $(tail -n 3 "$d/log")"
  expect 0 "$POVCODEC" convert "$d/$name.ph" "$d/$name.fs264.ph" --exact "$d/$name.exact" --to fs264

  # povcodec's render; its automatic radius is given to POV-Ray (whose own samples std::rand()).
  render() {
    expect 0 "$POVCODEC" render "$d/$name.ph" --truth "$SRC/scenes/$name.truth.json" --receiver "$receiver" \
      --size "$size" --format json --exr "$1" "${@:2}"
  }
  render "$d/povcodec.exr"
  radius=$("$PY" -c 'import json, sys; print("%.17g" % json.load(sys.stdin)["gather_radius"])' <"$TMP/out")
  checks=$((checks + 1))
  grep -q '"gather_tree": "map"' "$TMP/out" || fail "$label: render did not search the map's tree: $(cat "$TMP/out")"
  render "$d/povcodec.exact-tree.exr" --gather-tree exact

  "$PY" "$TMP/view.py" "$receiver" "$name.ph" >"$d/view.pov"
  view() {  # view NAME [DECLARATIONS...]: $d/NAME.exr
    local file=$d/$1.pov out=$1
    shift
    { printf '#declare Radius = %s;\n' "$radius"; printf '%s\n' "$@"; printf '#include "view.pov"\n'; } >"$file"
    povray_run "$PATCHED_POVRAY" "$d" "$file" +WT1 +FE "+O$out.exr" || fail "$label: $out: POV-Ray failed: $(tail -n 3 "$d/log")"
    checks=$((checks + 1))
    [[ -s $d/$out.exr ]] || fail "$label: $out: no image"
  }
  view legacy
  view exact "#declare LoadExact = \"$name.exact\";"
  view fs264 "#declare MapFile = \"$name.fs264.ph\";"

  for pair in legacy:legacy-edge exact:truth fs264:fs264-nearest; do
    compare "$d/${pair%%:*}.exr" "$d/povcodec.exr" "${pair#*:}"
    agrees "POV-Ray's ${pair%%:*} render against povcodec's ${pair#*:}"
  done
  # The map's tree is what the agreement needs: with the exact tree the same check fails.
  compare "$d/legacy.exr" "$d/povcodec.exact-tree.exr" legacy-edge
  holds "the exact tree is visibly off" 'rmse_rel > 0.0006 || max_rel > 0.015'

  # What each encoding changes, both tools (povcodec rounded to half, as POV-Ray's file): the
  # same picture (measured: mirror's legacy RMSE 1.320% in both, correlation 0.9998; grazing's
  # 15.753% in both, 1.000000); fs264's change is at the half floor on mirror (0.046% and
  # 0.047%; the residual is the rounding), 0.732% in both on grazing.
  compare --diff "$d/exact.exr" "$d/legacy.exr" "$d/povcodec.exr" truth legacy-edge --half
  holds "legacy's change" 'correlation >= 0.999 && residual_rms_rel <= 0.0006 && povcodec_rmse_rel / povray_rmse_rel > 0.98 && povcodec_rmse_rel / povray_rmse_rel < 1.02'
  compare --diff "$d/exact.exr" "$d/fs264.exr" "$d/povcodec.exr" truth fs264-nearest --half
  holds "fs264's change" 'residual_rms_rel <= 0.0006 && povcodec_rmse_rel / povray_rmse_rel > 0.8 && povcodec_rmse_rel / povray_rmse_rel < 1.25'
}

check_scene mirror mirror "$SRC/scenes/mirror.receiver.json"
# The same floor bumped 2.5 times as steeply (slopes up to 50 degrees): photons from behind the
# bumps, so the back-side cutoff decides pixels.
"$PY" -c 'import json, sys; r = json.load(open(sys.argv[1])); r["bump"]["amplitude"] *= 2.5; print(json.dumps(r))' \
  "$SRC/scenes/mirror.receiver.json" >"$TMP/steep.receiver.json"
check_scene mirror-steep mirror "$TMP/steep.receiver.json"
# grazing's floor by the mirror, where 4077 of its 5065 photons land (x 0 .. 4.8, z -4.2 .. 4.2).
echo '{"corner": [0, 0, 4.2], "u": [4.8, 0, 0], "v": [0, 0, -8.4], "normal": [0, 1, 0]}' >"$TMP/grazing.receiver.json"
check_scene grazing grazing "$TMP/grazing.receiver.json"

finish
