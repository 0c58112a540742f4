#!/usr/bin/env bash
# What a direction encoding costs in the picture (README, "FS264 in POV-Ray", "Render impact"):
# per scene, one shoot with the exact directions saved, the four encodings of those same photons,
# a render of each with the patched POV-Ray, against a render with the exact directions.
#
#   tools/render_impact.sh [-o DIR] [-W WIDTH] [-H HEIGHT] [-c PHOTONS] [-L DIR]... SCENE.pov...
#
# Needs $PATCHED_POVRAY (the binary `tools/dev.sh povray` prints last) and povcodec's build:
# $POVCODEC (default build/povcodec) and $IMAGE_DIFF (default build/tools/image_diff), and for
# the labelled pictures a Python with matplotlib, $PICTURE_PY (default /usr/bin/python3, Debian's).
# Defaults: DIR out/impact, 320 x 240.
#
# Per scene NAME, in DIR/NAME (POV-Ray runs there with no user configuration, +WT1 so that the
# renders repeat exactly, +Q9 -A, linear OpenEXR output +FE). The scene is read as it is: the
# photon files and the direction code are POV-Ray options of the patched binary (the Photon_*
# options, docs/povray-options.md), which win over the scene's own photons block, so a scene
# whose photons block a macro or an include file builds works unchanged.
#  1. shoot: Photon_Save_File=NAME.ph Photon_Save_Exact=NAME.exact Photon_Direction_Code=legacy;
#  2. NAME.SCHEME.ph for legacy, fs264, tuned16, oct24: `povcodec convert NAME.ph ... --exact
#     NAME.exact --to SCHEME`, every direction a fresh encode of the exact one;
#  3. `povcodec compare NAME.legacy.ph NAME.SCHEME.ph` must find the same counts and, record by
#     record in order, the same locations, colours (flux) and kd-tree info bytes: the maps
#     differ only in their directions;
#  4. SCHEME.exr: a render of each map (Photon_Load_File); exact.exr and exact2.exr: two renders
#     of NAME.legacy.ph with Photon_Load_Exact=NAME.exact (must be identical, else the noise
#     floor is reported); off.exr: photons off (off.pov: the scene followed by global_settings {
#     photons { gather 0, 0 } }, which disables them);
#  5. table.tsv: image_diff exact.exr off.exr SCHEME.exr... (lit pixels: exact - off > 1e-6 in
#     some channel; RMSE and max relative to the exact render's mean over them; visible pixels:
#     >= 2 of 255 levels after gamma 2.2); panels.png: exact, legacy, fs264, tuned16, oct24 side
#     by side over their error images on one scale (image_diff --png); strip.png: the same
#     panels labelled, each error panel with its RMSE and visible pixels, and the error scale
#     stated as a colour bar in percent of the exact render's lit mean (tools/impact_picture.py,
#     matplotlib; "all zero" in its place when no scheme changed a pixel).
# Prints a Markdown table of every scene and scheme on stdout; progress on stderr. Exit 0, 1 when
# a check failed (the maps are not the same photons), 2 usage, 3 a render or tool failed (with
# POV-Ray's own error line, e.g. a scene that includes a file none of the folders holds).
#
# Include files: the folders the installed POV-Ray reads them from (the Library_Path lines of
# its system povray.ini, $POVRAY_INI, default /etc/povray/3.7/povray.ini: Debian's include
# folder and those of povray-examples), then each -L DIR, then the scene's own folder.
# -c PHOTONS declares PhotonCount (Declare=PhotonCount=N) for scenes that read it.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
out=out/impact W=320 H=240 count=
libraries=()
usage() {
  echo "usage: tools/render_impact.sh [-o DIR] [-W WIDTH] [-H HEIGHT] [-c PHOTONS] [-L DIR]... SCENE.pov..." >&2
  exit 2
}
while getopts "o:W:H:c:L:" opt; do
  case $opt in
    o) out=$OPTARG ;;
    W) W=$OPTARG ;;
    H) H=$OPTARG ;;
    c) count=$OPTARG ;;
    L) [[ -d $OPTARG ]] || { echo "render_impact: -L $OPTARG: no such folder" >&2; exit 2; }
       libraries+=("$(cd "$OPTARG" && pwd)") ;;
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

# The installed POV-Ray's include folders: Library_Path in its system povray.ini (read when
# neither POVINI nor a user povray.ini names another; this script sets POVINI to its own).
system_ini=${POVRAY_INI:-/etc/povray/3.7/povray.ini}
system_libraries=()
if [[ -f $system_ini ]]; then
  while IFS= read -r l; do
    if [[ -d $l ]]; then system_libraries+=("$l"); fi
  done < <(sed -n 's/^[[:space:]]*Library_Path[[:space:]]*=[[:space:]]*"\{0,1\}\([^";]*[^";[:space:]]\)"\{0,1\}.*$/\1/Ip' "$system_ini")
fi

# render DIR SCENE IMAGE [OPTION...]: POV-Ray in DIR on SCENE (a path), no user configuration,
# log in DIR/IMAGE.log; on failure POV-Ray's own error lines are shown.
render() {
  local dir=$1 pov=$2 image=$3
  shift 3
  mkdir -p "$dir/.povray/3.7"
  : >"$dir/.povray/3.7/povray.conf"
  {
    printf '%s\n' Display=Off Verbose=Off Pause_When_Done=Off
    for l in "${system_libraries[@]}" "${libraries[@]}" "$sceneDir"; do
      printf 'Library_Path="%s"\n' "$l"
    done
  } >"$dir/render.ini"
  local declare=()
  [[ -n $count ]] && declare=("Declare=PhotonCount=$count")
  if ! (cd "$dir" && HOME="$dir" POVINI="$dir/render.ini" "$PATCHED_POVRAY" "+I$pov" "+O$image" \
          +W"$W" +H"$H" +Q9 -A -D +FE +WT1 "${declare[@]}" "$@" >"$image.log" 2>&1); then
    # POV-Ray's own error sentences, unwrapped (it wraps its messages at 80 columns)
    tr -s ' \n' '  ' <"$dir/$image.log" | grep -Eo '(Parse|Render|Fatal)? ?Error: ([^.]|\.[^ ])*\.' | head -n 3 >&2 || true
    fail "POV-Ray failed on $pov; see $dir/$image.log"
  fi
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
  say "$name: shoot (Photon_Save_File, Photon_Save_Exact)"
  render "$dir" "$abs" shoot.exr Photon_Save_File="$name.ph" Photon_Save_Exact="$name.exact" \
    Photon_Direction_Code=legacy
  if [[ ! -f $dir/$name.ph || ! -f $dir/$name.exact ]]; then
    tr -s ' \n' '  ' <"$dir/shoot.exr.log" | grep -Eo 'The Photon_\* options are ignored[^.]*\.|no photons[^.]*' |
      head -n 2 >&2 || true
    fail "$name: the shoot saved no $name.ph or $name.exact; see $dir/shoot.exr.log"
  fi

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
    render "$dir" "$abs" "$s.exr" Photon_Load_File="$name.$s.ph"
  done
  say "$name: render exact (twice) and photons off"
  render "$dir" "$abs" exact.exr Photon_Load_File="$name.legacy.ph" Photon_Load_Exact="$name.exact"
  render "$dir" "$abs" exact2.exr Photon_Load_File="$name.legacy.ph" Photon_Load_Exact="$name.exact"
  printf '#include "%s"\nglobal_settings { photons { gather 0, 0 } }\n' "$abs" >"$dir/off.pov"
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
