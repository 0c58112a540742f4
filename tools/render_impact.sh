#!/usr/bin/env bash
# What a direction encoding costs in the picture (README, "FS264 in POV-Ray", "Render impact"):
# per scene, one shoot with the exact directions saved, the four encodings of those same photons,
# a render of each with the patched POV-Ray, against a render with the exact directions.
#
#   tools/render_impact.sh [-o DIR] [-W WIDTH] [-H HEIGHT] [-c PHOTONS] SCENE.pov...
#
# Needs $PATCHED_POVRAY (the binary `tools/dev.sh povray` prints last) and povcodec's build:
# $POVCODEC (default build/povcodec) and $IMAGE_DIFF (default build/tools/image_diff), and for
# the labelled pictures a Python with matplotlib, $PICTURE_PY (default /usr/bin/python3, Debian's).
# Defaults: DIR out/impact, 320 x 240; -c sets the PhotonCount hook (scenes that have one).
#
# Per scene NAME, in DIR/NAME (POV-Ray runs there with no user or system configuration, +WT1 so
# that the renders repeat exactly, +Q9 -A, linear OpenEXR output +FE):
#  1. shoot: save_file NAME.ph with save_exact NAME.exact (the map itself is legacy);
#  2. NAME.SCHEME.ph for legacy, fs264, tuned16, oct24: `povcodec convert NAME.ph ... --exact
#     NAME.exact --to SCHEME`, every direction a fresh encode of the exact one;
#  3. `povcodec compare NAME.legacy.ph NAME.SCHEME.ph` must find the same counts and, record by
#     record in order, the same locations, colours (flux) and kd-tree info bytes: the maps
#     differ only in their directions;
#  4. SCHEME.exr: a render of each map (load_file); exact.exr and exact2.exr: two renders of
#     NAME.legacy.ph with load_exact NAME.exact (must be identical, else the noise floor is
#     reported); off.exr: photons off (the scene followed by global_settings { photons { gather
#     0, 0 } }, which disables them);
#  5. table.tsv: image_diff exact.exr off.exr SCHEME.exr... (lit pixels: exact - off > 1e-6 in
#     some channel; RMSE and max relative to the exact render's mean over them; visible pixels:
#     >= 2 of 255 levels after gamma 2.2); panels.png: exact, legacy, fs264, tuned16, oct24 side
#     by side over their error images on one scale (image_diff --png); strip.png: the same
#     panels labelled, each error panel with its RMSE and visible pixels, and the error scale
#     stated as a colour bar in percent of the exact render's lit mean (tools/impact_picture.py,
#     matplotlib; "all zero" in its place when no scheme changed a pixel).
# Prints a Markdown table of every scene and scheme on stdout; progress on stderr. Exit 0, 1 when
# a check failed (the maps are not the same photons), 2 usage, 3 a render or tool failed.
#
# The scene's global photons block has to honour these hooks (declared by the wrapper this
# script writes before including the scene; see scenes/mirror.pov):
#   #ifndef (MapFile) #declare MapFile = "x.ph"; #end   #ifndef (LoadMap) #declare LoadMap = 0; #end
#   photons { ... #if (LoadMap) load_file #else save_file #end MapFile
#             #ifdef (ExactFile) save_exact ExactFile #end
#             #ifdef (LoadExact) load_exact LoadExact #end }
# and declare no other global_settings photons block after that one. A scene whose code does
# not name MapFile gets them added to a copy, DIR/NAME/NAME.hooked.pov, by tools/photons_hooks.py
# (POV-Ray resets every photon setting at each photons block, so a block appended after the
# scene could not add them); its own folder stays on the include path (+L).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
out=out/impact W=320 H=240 count=
usage() {
  echo "usage: tools/render_impact.sh [-o DIR] [-W WIDTH] [-H HEIGHT] [-c PHOTONS] SCENE.pov..." >&2
  exit 2
}
while getopts "o:W:H:c:" opt; do
  case $opt in
    o) out=$OPTARG ;;
    W) W=$OPTARG ;;
    H) H=$OPTARG ;;
    c) count=$OPTARG ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
[[ $# -ge 1 ]] || usage
[[ $W =~ ^[0-9]+$ && $H =~ ^[0-9]+$ && ( -z $count || $count =~ ^[0-9]+$ ) ]] || usage
POVCODEC=${POVCODEC:-$root/build/povcodec}
IMAGE_DIFF=${IMAGE_DIFF:-$root/build/tools/image_diff}
PICTURE_PY=${PICTURE_PY:-/usr/bin/python3}  # Debian's, with matplotlib (tools/impact_picture.py)
[[ -n ${PATCHED_POVRAY:-} && -x $PATCHED_POVRAY ]] ||
  { echo "render_impact: set PATCHED_POVRAY to the patched POV-Ray (tools/dev.sh povray | tail -n 1)" >&2; exit 2; }
for tool in "$POVCODEC" "$IMAGE_DIFF"; do
  [[ -x $tool ]] || { echo "render_impact: no $tool: build povcodec first (tools/dev.sh build)" >&2; exit 2; }
done
for scene in "$@"; do
  [[ -f $scene ]] || { echo "render_impact: $scene: no such scene file" >&2; exit 3; }
done

say() { echo "render_impact: $*" >&2; }
fail() {
  echo "render_impact: $*" >&2
  exit "${2:-3}"
}
# RENDER_IMPACT_SCHEMES="legacy fs264 tuned16 tuned16-v1 oct24" adds the first tuned16 table
# (docs/render-impact.md, the horizon scene).
read -r -a SCHEMES <<<"${RENDER_IMPACT_SCHEMES:-legacy fs264 tuned16 oct24}"

# wrapper DIR FILE SCENE [DECLARATIONS...]: DIR/FILE, which declares the hooks and includes SCENE.
wrapper() {
  local dir=$1 file=$2 scene=$3
  shift 3
  {
    [[ -n $count ]] && printf '#declare PhotonCount = %s;\n' "$count"
    printf '%s\n' "$@"
    printf '#include "%s"\n' "$scene"
  } >"$dir/$file"
}

# render DIR POV IMAGE: POV-Ray in DIR, no user or system configuration, log in DIR/IMAGE.log;
# the scene's own folder ($sceneDir) on the include path.
render() {
  local dir=$1 pov=$2 image=$3
  mkdir -p "$dir/.povray/3.7"
  : >"$dir/.povray/3.7/povray.conf"
  printf '%s\n' Display=Off Verbose=Off Pause_When_Done=Off >"$dir/render.ini"
  (cd "$dir" && HOME="$dir" POVINI="$dir/render.ini" "$PATCHED_POVRAY" "+I$pov" "+O$image" \
     "+L$sceneDir" +W"$W" +H"$H" +Q9 -A -D +FE +WT1 >"$image.log" 2>&1) ||
    fail "POV-Ray failed on $dir/$pov; see $dir/$image.log"
}

status=0
table="| scene | scheme | RMSE / mean | max / mean | visible pixels |
|---|---|---|---|---|"
for scene in "$@"; do
  name=$(basename "$scene" .pov)
  abs=$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")
  dir=$out/$name
  rm -rf "$dir"
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  sceneDir=$(dirname "$abs")
  if ! "$here/photons_hooks.py" --has-hooks "$abs"; then
    "$here/photons_hooks.py" "$abs" "$dir/$name.hooked.pov" || exit 3
    say "$name: no render_impact hooks in the scene: added them to a copy ($name.hooked.pov)"
    abs=$dir/$name.hooked.pov
  fi

  say "$name: shoot (save_exact)"
  wrapper "$dir" shoot.pov "$abs" "#declare MapFile = \"$name.ph\";" "#declare ExactFile = \"$name.exact\";"
  render "$dir" shoot.pov shoot.exr
  [[ -f $dir/$name.ph && -f $dir/$name.exact ]] || fail "$name: the shoot saved no $name.ph or $name.exact (does the scene honour MapFile and ExactFile?)"

  for s in "${SCHEMES[@]}"; do
    "$POVCODEC" convert -q "$dir/$name.ph" "$dir/$name.$s.ph" --exact "$dir/$name.exact" --to "$s" ||
      fail "$name: povcodec convert --to $s failed"
  done
  # Same photons: compare's byte report must show no difference outside the direction bytes.
  for s in "${SCHEMES[@]}"; do
    "$POVCODEC" compare --format json "$dir/$name.legacy.ph" "$dir/$name.$s.ph" >"$dir/compare.$s.json" || true
    python3 - "$dir/compare.$s.json" <<'PYEOF' || { say "$name: $s: not the same photons as legacy"; status=1; }
import json, sys
r = json.load(open(sys.argv[1]))
# record by record, in order: counts, locations, colours (flux) and kd-tree info bytes
if not r["same_counts"] or r["locations_differ"] or r["colours_differ"] or r["info_differ"]:
    print({k: r[k] for k in ("same_counts", "locations_differ", "colours_differ", "info_differ")})
    sys.exit(1)
PYEOF
  done

  for s in "${SCHEMES[@]}"; do
    say "$name: render $s"
    wrapper "$dir" "$s.pov" "$abs" "#declare MapFile = \"$name.$s.ph\";" "#declare LoadMap = 1;"
    render "$dir" "$s.pov" "$s.exr"
  done
  say "$name: render exact (twice) and photons off"
  wrapper "$dir" exact.pov "$abs" "#declare MapFile = \"$name.legacy.ph\";" "#declare LoadMap = 1;" \
    "#declare LoadExact = \"$name.exact\";"
  render "$dir" exact.pov exact.exr
  render "$dir" exact.pov exact2.exr
  wrapper "$dir" off.pov "$abs" "#declare MapFile = \"$name.legacy.ph\";" "#declare LoadMap = 1;"
  echo 'global_settings { photons { gather 0, 0 } }' >>"$dir/off.pov"
  render "$dir" off.pov off.exr

  floor=
  if ! floor=$("$IMAGE_DIFF" --same "$dir/exact.exr" "$dir/exact2.exr"); then
    [[ -n $floor ]] || fail "$name: image_diff failed on the exact renders"
    say "$name: the two exact renders differ (noise floor): $floor"
  fi
  (cd "$dir" && "$IMAGE_DIFF" exact.exr off.exr "${SCHEMES[@]/%/.exr}") >"$dir/table.tsv" ||
    fail "$name: image_diff failed"
  [[ -n $floor ]] && echo "# exact vs exact2: $floor" >>"$dir/table.tsv"
  scale=$(cd "$dir" && "$IMAGE_DIFF" --png panels.png exact.exr "${SCHEMES[@]/%/.exr}") ||
    fail "$name: image_diff --png failed"
  scale=${scale##*error scale (white) }
  "$PICTURE_PY" "$here/impact_picture.py" "$dir/panels.png" "$dir/table.tsv" "$dir/strip.png" \
    --scale "$scale" --title "$name.pov at ${W}x$H: POV-Ray renders of the same photons, by direction encoding" ||
    fail "$name: tools/impact_picture.py failed"
  while IFS=$'\t' read -r image pixels lit mean rmse max visible; do
    [[ $image == image || $image == \#* ]] && continue
    table+=$'\n'"| $name | ${image%.exr} | $rmse | $max | $visible of $pixels ($lit lit) |"
  done <"$dir/table.tsv"
done
echo "$table"
exit "$status"
