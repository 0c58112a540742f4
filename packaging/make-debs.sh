#!/usr/bin/env bash
# Builds the Debian packages from what is already compiled (tools/dev.sh package runs it):
#   povcodec_VERSION_ARCH.deb      the executable, its image module, the man pages, the bash
#                                  completion, the example scenes
#   povcodec-dev_VERSION_ARCH.deb  the core library for renderers: headers, static library,
#                                  CMake package (find_package(povcodec), povcodec::core)
#   povray-povcodec_V_ARCH.deb     the patched POV-Ray as /usr/bin/povray-povcodec, beside the
#                                  stock povray (V: Debian's povray version, +povcodecN)
#
#   packaging/make-debs.sh BUILD_DIR PATCHED_POVRAY OUT_DIR
#
# BUILD_DIR is a configured and built povcodec tree (installed from with cmake --install);
# PATCHED_POVRAY the binary tools/povray/build.sh made (its build tree, two levels up, holds the
# Debian source it was built from, whose debian/changelog gives the version). Nothing is
# compiled here. Depends: comes from dpkg-shlibdeps, the files are stripped, man pages and
# changelogs compressed, owned by root, as lintian expects (docs/packaging.md). Prints the
# paths of the packages it wrote.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
src=$(cd "$here/.." && pwd)
if [[ $# -ne 3 || ! -d $1 || ! -x $2 ]]; then
  echo "usage: packaging/make-debs.sh BUILD_DIR PATCHED_POVRAY OUT_DIR" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
povray_binary=$2
out=$3

# The revision of povcodec's patch series in the povray-povcodec version: raise it when the
# patches or the packaging change while Debian's povray stays the same.
POVRAY_POVCODEC_REVISION=1
# The project has no mail address: .invalid says so (RFC 2606). DEBFULLNAME and DEBEMAIL, as
# dch reads them, name whoever builds the packages instead.
MAINTAINER="${DEBFULLNAME:-povcodec} <${DEBEMAIL:-povcodec@povcodec.invalid}>"

die() {
  echo "make-debs: $*" >&2
  exit 1
}
for tool in dpkg-deb dpkg-shlibdeps dpkg-parsechangelog strip gzip; do
  command -v "$tool" >/dev/null || die "$tool is missing (tools/dev.sh deps installs it)"
done
arch=$(dpkg --print-architecture)
version=$("$build/povcodec" --version | sed -n '1s/^povcodec //p')
[[ -n $version ]] || die "$build/povcodec --version names no version"
# Dates in the changelogs and the archives: the checkout's last commit, else now.
SOURCE_DATE_EPOCH=${SOURCE_DATE_EPOCH:-$(git -C "$src" log -1 --format=%ct 2>/dev/null || date +%s)}
export SOURCE_DATE_EPOCH
date_rfc2822=$(date -u -R -d "@$SOURCE_DATE_EPOCH")

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
rm -f "$out"/povcodec_*.deb "$out"/povcodec-dev_*.deb "$out"/povray-povcodec_*.deb  # older builds

# The Depends: dpkg-shlibdeps over the ELF files of a staged package (it wants a debian/control
# naming the package, so it gets one, in a folder of its own).
shlib_depends() {
  local root=$1 package=$2 f args=()
  mkdir -p "$tmp/shlibs-$package/debian"
  printf 'Source: %s\n\nPackage: %s\nArchitecture: any\n' "$package" "$package" \
    >"$tmp/shlibs-$package/debian/control"
  while IFS= read -r f; do args+=("-e$f"); done < <(find "$root" -type f -exec sh -c \
    'head -c 4 "$1" | grep -q "^.ELF" && echo "$1"' _ {} \;)
  (cd "$tmp/shlibs-$package" && dpkg-shlibdeps -O "${args[@]}" 2>"$tmp/shlibs-$package/log") |
    sed -n 's/^shlibs:Depends=//p'
}

# Owner, modes, compression and md5sums as a Debian package has them; then the control file
# from $control_fields and dpkg-deb.
finish_package() {
  local root=$1 name=$2 package_version=$3 control_fields=$4
  find "$root" -type d -exec chmod 0755 {} +
  find "$root" -type f -exec chmod 0644 {} +
  [[ -d $root/usr/bin ]] && chmod 0755 "$root"/usr/bin/*
  find "$root/usr/share/man" -type f -name '*.[0-9]' -exec gzip -9n {} + 2>/dev/null || true
  mkdir -p "$root/DEBIAN"
  {
    echo "Package: $name"
    echo "Version: $package_version"
    echo "Architecture: $arch"
    echo "Maintainer: $MAINTAINER"
    echo "Installed-Size: $(du -sk --exclude=DEBIAN "$root" | cut -f1)"
    printf '%s\n' "$control_fields"
  } >"$root/DEBIAN/control"
  (cd "$root" && find usr -type f -print0 | sort -z | xargs -0 md5sum) >"$root/DEBIAN/md5sums"
  chmod 0644 "$root/DEBIAN/control" "$root/DEBIAN/md5sums"
  local deb="$out/${name}_${package_version#*:}_$arch.deb"
  dpkg-deb --root-owner-group -Zxz --build "$root" "$deb.tmp" >/dev/null
  mv "$deb.tmp" "$deb"
  echo "$deb"
}

# A native package's changelog (povcodec's own): one entry for this build.
changelog() {  # NAME VERSION TEXT FILE
  printf '%s (%s) unstable; urgency=medium\n\n%s\n\n -- %s  %s\n' "$1" "$2" "$3" "$MAINTAINER" \
    "$date_rfc2822" | gzip -9n >"$4"
}

# The copyright file of povcodec's packages: Debian's machine-readable format, the licence text
# from LICENSE.
povcodec_copyright() {
  cat <<EOF
Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/
Upstream-Name: povcodec
Comment: The povcodec executable also holds code compiled from the header-only
 libraries CLI11 (BSD-3-Clause, Debian package libcli11-dev) and nlohmann/json
 (Expat, nlohmann-json3-dev), and the GNU C++ runtime linked statically
 (GPL-3+ with the GCC Runtime Library Exception, libstdc++-12-dev); see
 /usr/share/common-licenses/GPL-3 and those packages' copyright files.

Files: *
Copyright: $(sed -n 's/^Copyright (c) //p' "$src/LICENSE")
License: Expat

License: Expat
EOF
  sed -n '/^Permission is hereby granted/,$p' "$src/LICENSE" | sed -e 's/^$/./' -e 's/^/ /'
}

# ---- povcodec and povcodec-dev: cmake --install of the build, split in two ----
stage=$tmp/install
DESTDIR=$stage cmake --install "$build" --prefix /usr >/dev/null
[[ -x $stage/usr/bin/povcodec ]] || die "cmake --install $build put no usr/bin/povcodec"
ls "$stage"/usr/share/man/man1/povcodec.1 >/dev/null || die "cmake --install $build put no man pages"
root=$tmp/povcodec dev=$tmp/povcodec-dev
mkdir -p "$root" "$dev/usr/lib"
cp -a "$stage/usr" "$root/"
mv "$root/usr/include" "$dev/usr/"
mv "$root"/usr/lib/*.a "$root/usr/lib/cmake" "$dev/usr/lib/"
strip --strip-unneeded --remove-section=.comment --remove-section=.note \
  "$root/usr/bin/povcodec" "$root/usr/lib/povcodec/povcodec-image.so"
strip --strip-debug --remove-section=.comment --remove-section=.note --enable-deterministic-archives \
  "$dev"/usr/lib/*.a
for d in "$root" "$dev"; do
  name=$(basename "$d")
  mkdir -p "$d/usr/share/doc/$name"
  povcodec_copyright >"$d/usr/share/doc/$name/copyright"
  changelog "$name" "$version" "  * Built by tools/dev.sh package from the povcodec source tree." \
    "$d/usr/share/doc/$name/changelog.gz"
done
depends=$(shlib_depends "$root" povcodec)
[[ -n $depends ]] || die "dpkg-shlibdeps found no dependencies of povcodec: $(cat "$tmp"/shlibs-povcodec/log)"
finish_package "$root" povcodec "$version" "Section: graphics
Priority: optional
Depends: $depends
Suggests: povray-povcodec, povray
Description: converter and analyser for POV-Ray photon maps
 povcodec reads the photon maps POV-Ray saves (photons { save_file }) and
 re-encodes their photon directions: POV-Ray's legacy code, FS264, tuned16
 or the 24-bit oct24, and back, keeping every other byte. It describes a map
 (info), compares two (compare, with exit codes for scripts), measures the
 directions' error by latitude band (stats), prints a scheme's rows (scheme),
 benchmarks the codecs (bench) and estimates what direction precision changes
 in a rendered surface (render).
 .
 Maps in a scheme other than legacy need the patched POV-Ray of the
 povray-povcodec package; the stock povray renders them wrongly."
finish_package "$dev" povcodec-dev "$version" "Section: libdevel
Priority: optional
Depends: zlib1g-dev, libisal-dev, pkgconf | pkg-config
Description: povcodec's photon direction codecs, for renderers (development files)
 The static library, headers and CMake package of povcodec's core: the
 direction codecs (FS264, tuned16, oct24, POV-Ray's legacy code), the photon
 map reader and writer and their C interface (povcodec/c_api.h), as the patched
 POV-Ray of the povray-povcodec package links them. find_package(povcodec)
 then link povcodec::core."

# ---- povray-povcodec: the patched binary, renamed ----
tree=$(cd "$(dirname "$povray_binary")/.." && pwd)
[[ -f $tree/debian/changelog ]] || die "$tree/debian/changelog: not the build tree of Debian's povray source"
source_version=$(dpkg-parsechangelog -l "$tree/debian/changelog" -S Version)
stock=$(dpkg-query -W -f='${Version}' povray 2>/dev/null) ||
  die "the stock povray is not installed: povray-povcodec reads its configuration (apt-get install povray)"
# The stock package may be a binary rebuild of the same source (1:3.7.0.10-2+b2 of 1:3.7.0.10-2).
[[ $stock == "$source_version" || $stock == "$source_version"+b* ]] ||
  die "the patched POV-Ray was built from povray $source_version, the installed povray is $stock"
upstream=${source_version%-*}  # 1:3.7.0.10
povray_version=$source_version+povcodec$POVRAY_POVCODEC_REVISION
root=$tmp/povray-povcodec
doc=$root/usr/share/doc/povray-povcodec
mkdir -p "$root/usr/bin" "$root/usr/share/man/man1" "$doc/patches"
strip --strip-unneeded --remove-section=.comment --remove-section=.note \
  -o "$root/usr/bin/povray-povcodec" "$povray_binary"
cp "$here/povray-povcodec.1" "$root/usr/share/man/man1/"
for p in "$src"/tools/povray/*.patch; do gzip -9n <"$p" >"$doc/patches/$(basename "$p").gz"; done
# POV-Ray's own copyright file (the source's debian/copyright), with povcodec's parts added.
{
  awk 'NR > 1 && /^$/ && !done { exit } { print }' "$tree/debian/copyright"
  cat <<EOF
Comment: Debian's povray $source_version source package with povcodec's patch
 series applied (patches/ beside this file, each an AGPL-3.0+ derivative of
 POV-Ray), statically linked with povcodec's core library (Expat). The
 corresponding source: that Debian source package, the patches, and the
 povcodec source tree (tools/povray/build.sh builds it).
EOF
  awk 'NR > 1 && /^$/ { body = 1 } body { print }' "$tree/debian/copyright"
  cat <<EOF

Files: povcodec/*
Copyright: $(sed -n 's/^Copyright (c) //p' "$src/LICENSE")
License: Expat
Comment: povcodec's core library (src/core of povcodec), linked into
 /usr/bin/povray-povcodec.

Files: povcodec/tools/povray/*
Copyright: 1991-2013 Persistence of Vision Raytracer Pty. Ltd.
           $(sed -n 's/^Copyright (c) //p' "$src/LICENSE")
License: AGPL-3.0+

License: Expat
EOF
  sed -n '/^Permission is hereby granted/,$p' "$src/LICENSE" | sed -e 's/^$/./' -e 's/^/ /'
} >"$doc/copyright"
printf '%s (%s) unstable; urgency=medium\n\n%s\n\n -- %s  %s\n' povray-povcodec "$povray_version" \
  "  * Debian's povray $source_version with povcodec's patches (patches/), installed
    as /usr/bin/povray-povcodec beside the stock povray." "$MAINTAINER" "$date_rfc2822" |
  gzip -9n >"$doc/changelog.Debian.gz"
depends=$(shlib_depends "$root" povray-povcodec)
[[ -n $depends ]] || die "dpkg-shlibdeps found no dependencies of povray-povcodec: $(cat "$tmp"/shlibs-povray-povcodec/log)"
# The configuration (/etc/povray/3.7/povray.conf, povray.ini) is the stock povray's and the
# include files are povray-includes': the same 3.7 series.
finish_package "$root" povray-povcodec "$povray_version" "Section: graphics
Priority: optional
Depends: $depends, povray (>= $upstream), povray (<< 1:3.8~), povray-includes (>= $upstream)
Suggests: povcodec
Description: POV-Ray 3.7 patched for povcodec's photon direction codes
 Debian's POV-Ray $upstream with povcodec's patches, installed as
 /usr/bin/povray-povcodec beside the stock povray, whose configuration and
 include files it reads. Scenes choose how photon directions are stored with
 direction_code \"legacy\" (the default), \"fs264\", \"tuned16\" or \"oct24\" in
 global_settings { photons { ... } }; save_exact and load_exact write and use
 the exact directions. A scene without these keywords renders exactly as with
 the stock povray. load_file checks a map before using it.
 .
 The stock povray renders a map saved with another direction_code wrongly:
 convert it to legacy first (povcodec convert IN OUT --to legacy)."
