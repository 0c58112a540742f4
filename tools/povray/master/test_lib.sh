# Helpers for tests/povray/master_*.sh, the tests of POV-Ray master unpatched and patched
# (tools/povray/master/build.sh), sourced after tests/lib.sh. $POVRAY_MASTER and
# $POVRAY_MASTER_PATCHED are the binaries `tools/dev.sh povray-master --unpatched` and
# `tools/dev.sh povray-master` print; without them these tests report themselves skipped (77).
# The helpers of tests/povray/lib/patched_povray.sh (scene, pixels, same_pixels, map_counts,
# ...) come along; povray_run is redefined for 3.8 and the 3.7 one kept as povray_run_37.
if [[ -z ${POVRAY_MASTER:-} || -z ${POVRAY_MASTER_PATCHED:-} ]]; then
  echo "skipped: no POV-Ray master builds (export POVRAY_MASTER=\$(tools/dev.sh povray-master --unpatched | tail -n 1) POVRAY_MASTER_PATCHED=\$(tools/dev.sh povray-master | tail -n 1))"
  exit 77
fi
for bin in "$POVRAY_MASTER" "$POVRAY_MASTER_PATCHED"; do
  [[ -x $bin ]] || { echo "FAIL: $bin is not executable" >&2; exit 1; }
done
PATCHED_POVRAY_37=${PATCHED_POVRAY:-}
PATCHED_POVRAY=$POVRAY_MASTER_PATCHED  # patched_povray.sh's check; restored below
source "$SRC/tests/povray/lib/patched_povray.sh"
PATCHED_POVRAY=$PATCHED_POVRAY_37
eval "$(declare -f povray_run | sed '1s/^povray_run /povray_run_37 /')"

# povray_run BINARY DIR SCENE.pov [ARGS...]: as the 3.7 helper (DIR/image.ppm, DIR/log, W x H,
# the map relative to DIR), for 3.8: its user configuration is ~/.povray/3.8, empty here, and
# its include files those of the tree the binary was built in.
povray_run() {
  local bin=$1 dir=$2 pov=$3 include
  shift 3
  include=$(cd "$(dirname "$bin")/.." && pwd)/distribution/include
  mkdir -p "$dir/.povray/3.8"
  : >"$dir/.povray/3.8/povray.conf"
  printf '%s\n' Display=Off Verbose=Off Pause_When_Done=Off >"$dir/render.ini"
  (cd "$dir" && HOME="$dir" POVINI="$dir/render.ini" "$bin" "+I$pov" +Oimage.ppm +W$W +H$H +Q9 -A -D \
     +FP "+L$include" "$@" >log 2>&1)
}
