#!/usr/bin/env bash
# The Debian packages as a user gets them (tools/dev.sh test-all runs this after `package`; it
# installs and removes system packages, so it is not a CTest test and needs root):
#   tests/install/packages.sh DIST
# lintian on each .deb in DIST (no errors); apt-get install of all of them; povray-povcodec
# renders a bundled scene (installed with povcodec) with direction_code "fs264", povcodec info
# names the map's scheme, the man pages and the bash completion work; apt-get remove takes
# every file away again, and the stock povray is there and unchanged throughout (dpkg -V).
set -euo pipefail
dist=${1:?usage: tests/install/packages.sh DIST}
[[ $(id -u) -eq 0 ]] || { echo "packages.sh: installs packages: run as root" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0 checks=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}
check() {  # check WHAT CMD...: CMD succeeds
  local what=$1
  shift
  checks=$((checks + 1))
  "$@" >"$tmp/out" 2>&1 || fail "$what: $* failed: $(head -c 600 "$tmp/out")"
}
names=(povcodec povcodec-dev povray-povcodec)
debs=()
for n in "${names[@]}"; do
  found=("$dist/${n}_"*.deb)
  [[ ${#found[@]} -eq 1 && -f ${found[0]} ]] || { echo "packages.sh: need one $dist/${n}_*.deb, found ${found[*]}" >&2; exit 1; }
  debs+=("$(cd "$(dirname "${found[0]}")" && pwd)/$(basename "${found[0]}")")
done

# lintian: errors fail; the warnings kept are listed, with why, in docs/packaging.md.
checks=$((checks + 1))
lintian --fail-on error "${debs[@]}" >"$tmp/lintian" 2>&1 ||
  fail "lintian: $(grep '^E:' "$tmp/lintian" | head -n 5)"
grep -v '^running with root privileges' "$tmp/lintian" | sed "s|^|lintian: |" || true

# The stock povray before: installed, unmodified, and its binary's checksum.
check "povray installed" dpkg-query -W povray
check "dpkg -V povray before" dpkg -V povray
[[ -s $tmp/out ]] && fail "dpkg -V povray reports changes before the install: $(cat "$tmp/out")"
stock_sum=$(md5sum /usr/bin/povray)
stock_version=$(dpkg-query -W -f='${Version}' povray)

export DEBIAN_FRONTEND=noninteractive
apt-get remove -y -qq "${names[@]}" >/dev/null 2>&1 || true  # a previous run's, if any
check "apt-get install" apt-get install -y -qq "${debs[@]}"
for n in "${names[@]}"; do
  dpkg-query -W -f='${Status}' "$n" 2>/dev/null | grep -q "install ok installed" || fail "$n is not installed"
  dpkg -L "$n" >>"$tmp/files"
done
[[ $(command -v povcodec) == /usr/bin/povcodec ]] || fail "povcodec on PATH is $(command -v povcodec)"
[[ $(command -v povray-povcodec) == /usr/bin/povray-povcodec ]] || fail "povray-povcodec on PATH is $(command -v povray-povcodec)"
[[ $(md5sum /usr/bin/povray) == "$stock_sum" ]] || fail "/usr/bin/povray changed by the install"
dpkg-divert --list | grep -q povray && fail "a diversion of povray: $(dpkg-divert --list | grep povray)"

# Render the installed mirror scene with direction_code "fs264", as the README's tour does (an
# empty user povray.conf: the system's /etc/povray/3.7/povray.conf is read as for povray).
scenes=/usr/share/doc/povcodec/examples/scenes
[[ -f $scenes/mirror.pov ]] || fail "no $scenes/mirror.pov"
mkdir -p "$tmp/home/.povray/3.7" "$tmp/render"
: >"$tmp/home/.povray/3.7/povray.conf"
printf '#declare DirectionCode = "fs264";\n#include "%s/mirror.pov"\n' "$scenes" >"$tmp/render/tour.pov"
checks=$((checks + 1))
(cd "$tmp/render" && HOME=$tmp/home povray-povcodec +Itour.pov +W64 +H48 -D +FN >"$tmp/render.log" 2>&1) ||
  fail "povray-povcodec render: $(tail -n 5 "$tmp/render.log")"
check "povcodec info" povcodec info "$tmp/render/mirror.ph"
grep -q '^  scheme: fs264' "$tmp/out" || fail "povcodec info of the fs264 render: $(head -n 3 "$tmp/out")"
check "povcodec convert" povcodec convert "$tmp/render/mirror.ph" "$tmp/render/legacy.ph" --to legacy
check "povcodec render (the image module)" povcodec render "$tmp/render/legacy.ph" \
  --truth "$scenes/mirror.truth.json" --receiver "$scenes/mirror.receiver.json" --size 32x32 \
  --exr "$tmp/render/m.exr" --png "$tmp/render/m.png"
(HOME=$tmp/home povray-povcodec --version 2>&1 || true) | grep -v '^povray: cannot open' | head -n 1 |
  grep -q ", patched for povcodec$" || fail "povray-povcodec --version's first line does not name the patch"
checks=$((checks + 1))

# Man pages, through man's own search path.
for page in povcodec povcodec-convert povray-povcodec; do
  checks=$((checks + 1))
  MANWIDTH=80 man --warnings "$page" >"$tmp/man" 2>"$tmp/man.err" || fail "man $page failed: $(head -n 3 "$tmp/man.err")"
  [[ -s $tmp/man.err ]] && fail "man --warnings $page: $(head -n 3 "$tmp/man.err")"
  grep -q "^NAME" "$tmp/man" || fail "man $page has no NAME"
done
grep -q -- "--to" <(MANWIDTH=80 man povcodec-convert 2>/dev/null) || fail "man povcodec-convert does not list --to"

# The completion, loaded by bash-completion on demand, as an interactive shell does.
checks=$((checks + 1))
bash -c 'source /usr/share/bash-completion/bash_completion
         _completion_loader povcodec
         COMP_WORDS=(povcodec convert a.ph b.ph --to ""); COMP_CWORD=5; _povcodec
         printf "%s\n" "${COMPREPLY[@]}"' >"$tmp/completion" 2>&1 || true
sort "$tmp/completion" | tr '\n' ' ' | grep -q "fs264 legacy oct24 tuned16" ||
  fail "completion of 'povcodec convert a.ph b.ph --to ': $(tr '\n' ' ' <"$tmp/completion")"

# Removed again: no file of theirs left, the stock povray as it was.
check "apt-get remove" apt-get remove -y -qq "${names[@]}"
for n in "${names[@]}"; do
  dpkg-query -W -f='${Status}' "$n" 2>/dev/null | grep -q "install ok installed" && fail "$n still installed"
done
sort -u "$tmp/files" | while IFS= read -r f; do
  if [[ -f $f || -L $f ]] && ! dpkg -S "$f" >/dev/null 2>&1; then echo "$f"; fi
done >"$tmp/left"
[[ -s $tmp/left ]] && fail "left behind by apt-get remove: $(head -n 5 "$tmp/left" | tr '\n' ' ')"
checks=$((checks + 1))
command -v povray-povcodec >/dev/null && fail "povray-povcodec still on PATH"
check "dpkg -V povray after" dpkg -V povray
[[ -s $tmp/out ]] && fail "dpkg -V povray after the removal: $(cat "$tmp/out")"
[[ $(dpkg-query -W -f='${Version}' povray) == "$stock_version" ]] || fail "povray's version changed"
[[ $(md5sum /usr/bin/povray) == "$stock_sum" ]] || fail "/usr/bin/povray changed"
echo "$((checks - failures)) passed, $failures failed"
[[ $failures -eq 0 ]]
