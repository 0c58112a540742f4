#!/usr/bin/env bash
# Builds POV-Ray master (3.8.0-alpha, commit d3b2ad17) twice from its source tarball: as it is
# (unpatched) and with the upstream series in this folder (tools/povray/master/*.patch, FS264 and
# oct24 written into POV-Ray's own tree; no povcodec header or library). See docs/upstream.md.
#
#   tools/povray/master/build.sh              build both, print the patched binary's path
#   tools/povray/master/build.sh --unpatched  build both, print the unpatched binary's path
#
# The tarball: $POVCODEC_POVRAY_MASTER_TARBALL, else ../shared/povray/povray-master-d3b2ad17.tar.xz
# beside the checkout (the folder next to the repository root). Nothing is installed: the
# unpacked source and the two build trees live in the cache, $POVCODEC_CACHE (default
# $HOME/.cache/povcodec), under povray-master/. The build needs POV-Ray's build dependencies
# (Debian: `apt-get build-dep povray`, which tools/povray/build.sh installs for 3.7).
#
# The last line on stdout is the binary's path; progress goes to stderr, the compilers' output
# to povray-master/build-{unpatched,patched}.log in the cache. Exit 3: no tarball (one line
# says where to put it); any other failure exits 1.
#
# Each step is skipped when done, so a second run takes seconds:
#  1. the tarball, checked against its sha256, unpacked into povray-master/src (pristine);
#  2. each build tree: a copy of src (the patched one with the series applied by `git apply`
#     to fresh copies of the files it touches; a file is copied into the tree only when its
#     content changed, so make recompiles only what a change reaches), unix/prebuild.sh and
#     ./configure as the tarball's README says, again only when the configure arguments or the
#     series' list of new files change (prebuild.sh lists the source files in Makefile.am);
#  3. make, unless nothing that goes into the binary changed since it was built (a stamp).
# The configure options are POV-Ray's defaults but -march=native (see ARGS), the same for both
# trees, so speed comparisons between them are fair.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../../.." && pwd)
want=patched
case "${1:-}" in
  "") ;;
  --unpatched) want=unpatched ;;
  *)
    echo "usage: tools/povray/master/build.sh [--unpatched]" >&2
    exit 2
    ;;
esac

COMMIT=d3b2ad173c342a566b2a22e4c4b580b9513d3f4a
SHA256=dae49818aabe35caf0834a271f77b81c7d3cbc8c1879af8f155285fce4857eec
tarball=${POVCODEC_POVRAY_MASTER_TARBALL:-$root/../shared/povray/povray-master-d3b2ad17.tar.xz}
cache=${POVCODEC_CACHE:-$HOME/.cache/povcodec}/povray-master
src=$cache/src/povray-master
mkdir -p "$cache"
# One build at a time per cache (a worktree's tests and CI's fresh clone may share it).
exec 9>"$cache/.lock"
flock 9

say() { echo "povray master build: $*" >&2; }
die() {
  say "$*"
  exit 1
}

# 1. The pristine source.
unpack() {
  [[ -f $cache/src/.complete ]] && return 0
  if [[ ! -f $tarball ]]; then  # exit 3: tools/dev.sh test then runs without master
    say "no POV-Ray master tarball at $tarball: put povray-master-d3b2ad17.tar.xz (POV-Ray commit ${COMMIT:0:8}) there or set POVCODEC_POVRAY_MASTER_TARBALL"
    exit 3
  fi
  [[ $(sha256sum "$tarball" | cut -d' ' -f1) == "$SHA256" ]] ||
    die "$tarball: sha256 is not $SHA256 (not POV-Ray master at ${COMMIT:0:8} as README.md beside it describes)"
  say "unpacking $tarball"
  rm -rf "$cache/src.tmp"
  mkdir -p "$cache/src.tmp"
  tar -xJf "$tarball" -C "$cache/src.tmp"
  [[ -d $cache/src.tmp/povray-master/source ]] || die "$tarball did not unpack to povray-master/"
  rm -rf "$cache/src"
  mv "$cache/src.tmp" "$cache/src"
  touch "$cache/src/.complete"
}

patches() { ls "$here"/[0-9][0-9][0-9][0-9]-*.patch 2>/dev/null | grep -v '/0000-' || true; }

# The series applied to fresh copies of the files it touches (and of those an earlier series
# touched), in a staging tree; copies into the tree only what differs. Prints what it copied.
apply_series() {
  local tree=$1 stage f p all files
  stage=$(mktemp -d)
  files=$(patches | xargs -r sed -n 's|^+++ b/||p' | sort -u)
  all=$(printf '%s\n' $files $(cat "$tree/.series-files" 2>/dev/null) | sort -u)
  for f in $all; do
    mkdir -p "$stage/$(dirname "$f")"
    if [[ -f $src/$f ]]; then cp "$src/$f" "$stage/$f"; fi
  done
  for p in $(patches); do
    (cd "$stage" && git apply -p1 --whitespace=nowarn "$p") ||
      die "$(basename "$p") does not apply to POV-Ray master ${COMMIT:0:8}"
  done
  for f in $all; do
    if [[ ! -f $stage/$f ]]; then
      [[ -f $tree/$f ]] && rm -f "$tree/$f" && echo "$f"
    elif ! cmp -s "$stage/$f" "$tree/$f"; then
      mkdir -p "$tree/$(dirname "$f")"
      cp "$stage/$f" "$tree/$f"
      echo "$f"
    fi
  done
  printf '%s\n' $files >"$tree/.series-files"
  rm -rf "$stage"
}

# Files the series adds (prebuild.sh must list them in source/Makefile.am).
new_files() { patches | xargs -r grep -h -A1 '^--- /dev/null' | sed -n 's|^+++ b/||p' | sort -u; }

# 2. and 3. One build tree: "unpatched" or "patched". Both are configured alike (the same
# COMPILED_BY, so the same config.h), and the patched tree starts as a copy of the built
# unpatched one, so its first build recompiles only what the series reaches.
# --disable-optimiz-arch leaves out POV-Ray's -march=native: a cached binary must run on any
# x86-64 machine that shares the cache (CI), and under valgrind (tools/povray/master/bench.sh
# callgrind), which does not know AVX-512. The rest are POV-Ray's defaults (-O3 -ffast-math).
ARGS=("COMPILED_BY=povcodec tools/povray/master/build.sh (POV-Ray master ${COMMIT:0:8})" --disable-optimiz-arch)
build_tree() {
  local kind=$1 tree=$cache/build-$1 log=$cache/build-$1.log binary setup changed series stamp start
  binary=$tree/unix/povray
  setup="${ARGS[*]}"
  if [[ $kind == patched ]]; then
    setup="$setup
series adds: $(new_files | tr '\n' ' ')"
  fi
  if ! [[ -f $tree/.configured && $(cat "$tree/.configured") == "$setup" ]]; then
    say "setting up the $kind build tree $tree"
    rm -rf "$tree"
    if [[ $kind == patched ]]; then
      cp -a "$cache/build-unpatched" "$tree"
      rm -f "$tree/.configured" "$tree/.built"
      apply_series "$tree" >/dev/null
    else
      cp -a "$src" "$tree"
    fi
    (cd "$tree/unix" && ./prebuild.sh) >"$log" 2>&1 || die "unix/prebuild.sh failed; see $log"
    say "configuring ($kind)"
    (cd "$tree" && ./configure "${ARGS[@]}") >>"$log" 2>&1 || die "configure failed; see $log"
    printf '%s' "$setup" >"$tree/.configured"
  fi
  changed= series=
  if [[ $kind == patched ]]; then
    changed=$(apply_series "$tree")
    series=$(patches)
  fi
  stamp=$(cat "$tree/.configured" $series | sha256sum | cut -d' ' -f1)
  if [[ -x $binary && -f $tree/.built && $(cat "$tree/.built") == "$stamp" ]]; then
    return 0
  fi
  if [[ -n $changed ]]; then say "patched files changed: $(echo $changed)"; fi
  say "building $kind (make -j$(nproc): unpatched about 5 minutes on 2 free cores, patched then about 2; log: $log)"
  start=$(date +%s)
  if ! make -C "$tree" -j"$(nproc)" >>"$log" 2>&1; then
    grep -E 'error|Error' "$log" | tail -n 20 >&2
    die "make failed ($kind); see $log"
  fi
  [[ -x $binary ]] || die "make succeeded but there is no $binary"
  echo "$stamp" >"$tree/.built"
  say "built $kind in $(($(date +%s) - start)) s"
}

unpack
build_tree unpatched
build_tree patched
echo "$cache/build-$want/unix/povray"
