#!/usr/bin/env bash
# Builds the patched POV-Ray (README, "FS264 in POV-Ray"): Debian's povray 3.7.0.10 source package
# with the patch series tools/povray/*.patch, linked against this checkout's povcodec::core
# (the static library and its headers: the codecs are povcodec's, not a copy). Nothing is
# installed on the system: the source, the build tree and povcodec's library and headers live
# in the cache, $POVCODEC_CACHE (default $HOME/.cache/povcodec), under povray/. The stock
# `povray` package stays as it is.
#
#   tools/povray/build.sh POVCODEC_BUILD_DIR     (tools/dev.sh povray builds povcodec, then this)
#   POVCODEC_POVRAY_CONTROL=1 tools/povray/build.sh POVCODEC_BUILD_DIR
#
# The second form builds the control for speed comparisons (tools/bench_povray.sh): the same
# source, configure arguments and flags, without the patches, in its own tree
# (build-3.7.0.10-unpatched), so that a difference against the patched binary is the patches'
# code and one against Debian's /usr/bin/povray is the build's.
#
# The last line on stdout is the path of the built binary; progress goes to stderr, the
# compiler's output to povray/build.log in the cache.
#
# Steps, each skipped when already done (as root where it installs; run again it takes seconds):
#  1. deb-src entries: when apt knows no source for povray, one deb-src entry per deb entry of
#     the machine's own apt sources (/etc/apt/sources.list and sources.list.d), written to
#     sources.list.d/povcodec-src-*.  No host name is written here: they come from the machine.
#  2. `apt-get source povray` (3.7.0.10) into the cache, and `apt-get build-dep povray` unless
#     dpkg-checkbuilddeps finds the build dependencies installed.
#  3. povcodec's static library (libpovcodec_core.a from POVCODEC_BUILD_DIR) and its public
#     headers copied into the prefix the build uses, file by file, only where the content
#     differs: unchanged files keep their times, a changed header recompiles what includes
#     it, a changed library relinks.
#  4. The build tree: a copy of the source, set up as debian/rules does (system libraries, not
#     the bundled ones), configured with Debian's compiler flags (dpkg-buildflags, -O3) and the
#     paths of Debian's package (/usr, /etc: the patched binary reads the same povray.conf and
#     include files as the stock one). Dependency tracking stays on, so a rebuild is incremental.
#  5. The patches, applied to fresh copies of the files they touch; a file is copied into the
#     build tree only when its content changed, so make recompiles only what a change reaches.
#  6. make, unless nothing that goes into the binary changed since it was built (a stamp).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [[ $# -ne 1 || ! -d $1 ]]; then
  echo "usage: tools/povray/build.sh POVCODEC_BUILD_DIR" >&2
  exit 2
fi
povcodec_build=$(cd "$1" && pwd)
headers=$(cd "$here/../../src/core/include" && pwd)

VERSION=3.7.0.10
cache=${POVCODEC_CACHE:-$HOME/.cache/povcodec}/povray
src=$cache/src/povray-$VERSION   # pristine: apt-get source (Debian's own patches applied)
control=${POVCODEC_POVRAY_CONTROL:-}
tree=$cache/build-$VERSION${control:+-unpatched}  # the build tree
prefix=$cache/povcodec           # povcodec as the build links it
binary=$tree/unix/povray
log=$cache/build${control:+-unpatched}.log
mkdir -p "$cache"
# One build at a time per cache (a worktree's tests and CI's fresh clone may share it).
exec 9>"$cache/.lock${control:+-unpatched}"
flock 9

say() { echo "povray build: $*" >&2; }
die() {
  say "$*"
  exit 1
}
need_root() { [[ $(id -u) -eq 0 ]] || die "$1: run as root (or install it yourself)"; }

# 1. Source entries derived from the machine's apt sources.
source_entries() {
  apt-cache showsrc povray 2>/dev/null | grep -q '^Package: povray' && return 0
  need_root "apt has no source entry for povray"
  say "adding deb-src entries derived from the apt sources"
  /usr/bin/python3 - <<'PYEOF'
import glob, os, re
out_dir = "/etc/apt/sources.list.d"
def name_of(path):
    return "povcodec-src-" + re.sub(r"[^A-Za-z0-9_.-]", "_", os.path.basename(path).rsplit(".", 1)[0])
# One-line format: every "deb ..." line becomes "deb-src ...".
for path in ["/etc/apt/sources.list"] + sorted(glob.glob(out_dir + "/*.list")):
    if not os.path.isfile(path) or os.path.basename(path).startswith("povcodec-src-"):
        continue
    lines = [re.sub(r"^deb(\s)", r"deb-src\1", l) for l in open(path).read().splitlines()
             if re.match(r"^deb\s", l)]
    if lines:
        open(os.path.join(out_dir, name_of(path) + ".list"), "w").write("\n".join(lines) + "\n")
# deb822 format: every stanza whose Types has "deb" gets a copy with Types: deb-src.
for path in sorted(glob.glob(out_dir + "/*.sources")):
    if os.path.basename(path).startswith("povcodec-src-"):
        continue
    stanzas = []
    for stanza in re.split(r"\n\s*\n", open(path).read()):
        fields = stanza.strip("\n").splitlines()
        types = [l for l in fields if l.lower().startswith("types:")]
        if not types or "deb" not in types[0].split(":", 1)[1].split():
            continue
        enabled = [l for l in fields if l.lower().startswith("enabled:")]
        if enabled and enabled[0].split(":", 1)[1].strip().lower() == "no":
            continue
        stanzas.append("\n".join("Types: deb-src" if l.lower().startswith("types:") else l
                                 for l in fields))
    if stanzas:
        open(os.path.join(out_dir, name_of(path) + ".sources"), "w").write("\n\n".join(stanzas) + "\n")
PYEOF
  apt-get update -qq || true  # a third-party source without deb-src fails; povray's is what counts
  apt-cache showsrc povray 2>/dev/null | grep -q '^Package: povray' ||
    die "still no source package for povray after adding deb-src entries"
}

# 2. The source package and the build dependencies.
fetch_source() {
  [[ -f $cache/src/.complete ]] && return 0
  source_entries
  command -v dpkg-source >/dev/null || {
    need_root "dpkg-dev is missing"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends dpkg-dev >/dev/null
  }
  say "fetching the povray source package"
  rm -rf "$cache/src.tmp"
  mkdir -p "$cache/src.tmp"
  (cd "$cache/src.tmp" && apt-get source -qq povray >&2)
  [[ -d $cache/src.tmp/povray-$VERSION ]] ||
    die "apt-get source povray did not give povray-$VERSION (the patches are for $VERSION): $(ls "$cache/src.tmp")"
  rm -rf "$cache/src"
  mv "$cache/src.tmp" "$cache/src"
  touch "$cache/src/.complete"
}

build_deps() {
  (cd "$src" && dpkg-checkbuilddeps >/dev/null 2>&1) && return 0
  need_root "the build dependencies of povray are missing"
  source_entries
  say "installing the build dependencies (apt-get build-dep povray)"
  DEBIAN_FRONTEND=noninteractive apt-get build-dep -y -qq povray >/dev/null
}

# Compiler flags and paths as debian/rules and dh_auto_configure give them (without -g, which
# does not change the code, and without dependency tracking switched off).
export DEB_BUILD_MAINT_OPTIONS=hardening=+all
configure_args() {
  local cxxflags
  cxxflags="$(dpkg-buildflags --get CXXFLAGS | sed -e 's/ -ffile-prefix-map=[^ ]*//' -e 's/^-g //') -O3"
  printf '%s\n' --prefix=/usr --sysconfdir=/etc --localstatedir=/var --disable-optimiz \
    --disable-strip --with-boost-thread=boost_thread \
    "COMPILED_BY=povcodec tools/povray/build.sh (Debian povray $VERSION source, povcodec patches)" \
    "CXXFLAGS=$cxxflags" "CPPFLAGS=$(dpkg-buildflags --get CPPFLAGS) -I$prefix/include" \
    "LDFLAGS=$(dpkg-buildflags --get LDFLAGS)" \
    "LIBS=-L$prefix/lib -lpovcodec_core $(pkg-config --libs libisal) -lz"
}

# 5. Applies the series to fresh copies of the files it touches (and restores the files an
# earlier series touched); copies into the tree only what differs. Prints the changed files.
apply_patches() {
  [[ -n $control ]] && return 0  # the control: Debian's source as it is
  local stage f p
  stage=$(mktemp -d)
  local files
  files=$(sed -n 's|^+++ b/||p' "$here"/*.patch | sort -u)
  local all
  all=$(printf '%s\n' $files $(cat "$tree/.povcodec-patched" 2>/dev/null) | sort -u)
  for f in $all; do
    mkdir -p "$stage/$(dirname "$f")"
    cp "$src/$f" "$stage/$f"
  done
  for p in "$here"/*.patch; do
    patch -s -p1 -N -r - --no-backup-if-mismatch -d "$stage" <"$p" >&2 ||
      die "$(basename "$p") does not apply to Debian's povray $VERSION"
  done
  for f in $all; do
    if ! cmp -s "$stage/$f" "$tree/$f"; then
      cp "$stage/$f" "$tree/$f"
      echo "$f"
    fi
  done
  printf '%s\n' $files >"$tree/.povcodec-patched"
  rm -rf "$stage"
}

# 4. The build tree, configured once (again when the configure arguments change).
setup_tree() {
  local args
  args=$(configure_args)
  if [[ -f $tree/.configured ]] && [[ $(cat "$tree/.configured") == "$args" ]]; then
    return 0
  fi
  say "setting up the build tree $tree"
  rm -rf "$tree"
  cp -a "$src" "$tree"
  (cd "$tree/unix/config" && for ax in *.m4; do
     if [[ ! -h $ax && -f /usr/share/aclocal/$ax ]]; then mv "$ax" "$ax.dist"; ln -s "/usr/share/aclocal/$ax"; fi
   done)
  [[ -d $tree/libraries ]] && mv "$tree/libraries" "$tree/libraries.donotuse"
  apply_patches >/dev/null
  (cd "$tree/unix" && ./prebuild.sh) >"$log" 2>&1 || die "unix/prebuild.sh failed; see $log"
  local argv=()
  mapfile -t argv <<<"$args"
  say "configuring"
  (cd "$tree" && ./configure "${argv[@]}") >>"$log" 2>&1 || die "configure failed; see $log"
  printf '%s' "$args" >"$tree/.configured"
}

# 3. povcodec's library (as built in POVCODEC_BUILD_DIR) and public headers (src/core/include)
# into the prefix the build uses, file by file where the content differs; prints "changed"
# when anything changed.
install_povcodec() {
  local f changed= lib=$povcodec_build/src/core/libpovcodec_core.a
  [[ -f $lib ]] || die "no $lib: build povcodec first (tools/dev.sh povray does)"
  mkdir -p "$prefix/lib" "$prefix/include"
  if ! cmp -s "$lib" "$prefix/lib/libpovcodec_core.a"; then
    cp "$lib" "$prefix/lib/libpovcodec_core.a"
    changed=1
  fi
  while IFS= read -r f; do
    if ! cmp -s "$headers/$f" "$prefix/include/$f"; then
      mkdir -p "$prefix/include/$(dirname "$f")"
      cp "$headers/$f" "$prefix/include/$f"
      changed=1
    fi
  done < <(cd "$headers" && find . -type f -name '*.h' | sed 's|^\./||')
  [[ -n $changed ]] && echo changed
  return 0
}

fetch_source
build_deps
povcodec_changed=$(install_povcodec)  # before configure: its link tests name the library
setup_tree
changed_sources=$(apply_patches)
[[ -n $povcodec_changed ]] && rm -f "$binary"  # make does not see a library named in LIBS

if [[ -n $control ]]; then
  stamp=$(sha256sum <"$tree/.configured" | cut -d' ' -f1)
else
  stamp=$( (cat "$here"/*.patch "$tree/.configured" "$prefix/lib/libpovcodec_core.a" \
            "$prefix/include/povcodec/c_api.h") | sha256sum | cut -d' ' -f1)
fi
if [[ -x $binary && -f $tree/.built && $(cat "$tree/.built") == "$stamp" ]]; then
  echo "$binary"
  exit 0
fi
[[ -n $changed_sources ]] && say "patched files changed: $(echo $changed_sources)"
say "building (make -j$(nproc); a first build took 18 minutes on a 2-core machine; log: $log)"
start=$(date +%s)
if ! make -C "$tree" -j"$(nproc)" >>"$log" 2>&1; then
  grep -E 'error|Error' "$log" | tail -n 20 >&2
  die "make failed; see $log"
fi
[[ -x $binary ]] || die "make succeeded but there is no $binary"
echo "$stamp" >"$tree/.built"
say "built in $(($(date +%s) - start)) s"
echo "$binary"
