#!/usr/bin/env bash
# Benchmark helper (not a test): the two POV-Ray master builds of tools/povray/master/build.sh,
# unpatched and patched, rebuilt with -falign-functions=64 added to POV-Ray's own flags, so that
# every function of both binaries starts on a 64-byte boundary.
#
#   tools/povray/master/build_aligned.sh    prints the unpatched binary, then the patched one
#
# Why: the series changes the size of code linked before the renderer's hot functions, so they
# land at other offsets within cache lines, and with the default 16-byte alignment that moves
# the render's CPU time by 1 to 3% for every scheme, legacy too: two builds whose render code is
# the same instructions rendered legacy at 1.006 and 1.020 of unpatched master
# (docs/upstream.md, "Speed"). Aligned alike in both builds, the comparison measures the
# series' own cost:
#
#   { read -r u; read -r p; } < <(tools/povray/master/build_aligned.sh)
#   POVRAY_MASTER=$u POVRAY_MASTER_PATCHED=$p tools/povray/master/bench.sh cpu 9 2750000 640x480
#
# The copies live beside the build trees in the cache (povray-master/aligned-{unpatched,patched});
# each is rebuilt whole (about 2 minutes on 2 cores) when its build tree was rebuilt since.
# Progress and the compilers' output go to povray-master/aligned-*.log.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cache=${POVCODEC_CACHE:-$HOME/.cache/povcodec}/povray-master
"$here/build.sh" >/dev/null
for kind in unpatched patched; do
  tree=$cache/build-$kind copy=$cache/aligned-$kind log=$cache/aligned-$kind.log
  # The build tree's binary stands for everything in it: rebuilt, it is a new file.
  stamp=$(stat -c '%Y %s' "$tree/unix/povray")
  if ! [[ -x $copy/unix/povray && $(cat "$copy/.aligned-from" 2>/dev/null) == "$stamp" ]]; then
    echo "povray master aligned: rebuilding a copy of $tree with -falign-functions=64 (log: $log)" >&2
    rm -rf "$copy"
    cp -a "$tree" "$copy"
    flags=$(sed -n 's/^CXXFLAGS = //p' "$copy/source/Makefile")
    [[ -n $flags ]] || { echo "povray master aligned: no CXXFLAGS in $copy/source/Makefile" >&2; exit 1; }
    (cd "$copy" && make clean && make -j2 CXXFLAGS="$flags -falign-functions=64") >"$log" 2>&1 ||
      { echo "povray master aligned: make failed; see $log" >&2; exit 1; }
    printf '%s' "$stamp" >"$copy/.aligned-from"
  fi
  echo "$copy/unix/povray"
done
