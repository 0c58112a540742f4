#!/usr/bin/env bash
# Writes the man pages povcodec(1) and povcodec-CMD(1), one per command, into OUT_DIR, all made
# by help2man from the --help of the povcodec just built (a build step: src/cli/CMakeLists.txt),
# so a page cannot say other than --help. The commands are those `povcodec --help` lists; each
# page's NAME line is the start of the command's description there. What --help does not say
# (exit status, files, the other pages) comes from povcodec.h2m and command.h2m beside this.
#   make_man_pages.sh POVCODEC OUT_DIR
set -euo pipefail
povcodec=$1 out=$2
# A sanitizer build's binary runs here too; leaks are the test suite's to find, not the build's.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
version=$("$povcodec" --version | sed -n '1s/^povcodec //p')
[[ -n $version ]] || { echo "make_man_pages.sh: $povcodec --version printed no version" >&2; exit 1; }

# "NAME  description" lines of the Commands section (continuation lines are indented more).
"$povcodec" --help >"$tmp/help"
awk '/^[A-Za-z].*:$/ { on = ($0 ~ /^Commands:/); next }
     on && /^  [a-z]/ { name = $1; sub(/^  [a-z]+ +/, ""); print name "\t" $0 }' "$tmp/help" >"$tmp/commands"
[[ -s $tmp/commands ]] || { echo "make_man_pages.sh: $povcodec --help lists no commands" >&2; exit 1; }

# The whatis line from a description: without parentheses, up to the first ':' or '. ', or the
# first ', ' when that is still long; lower-case first letter, as man pages have it.
whatis() {
  sed -e 's/ ([^()]*)//g' -e 's/[:.] .*//' -e 's/[:.]$//' <<<"$1" |
    awk '{ if (length($0) > 60) sub(/, .*/, ""); print tolower(substr($0, 1, 1)) substr($0, 2) }'
}

pages=()
# CLI11 starts every description in one column; an option whose name and type end one column
# short of it is followed by a single space, which help2man takes for part of the name (a
# hanging paragraph without the option's own entry). Two spaces there, nothing else changed.
spaced() {
  awk 'NR == FNR { if (match($0, /^          +[^ ]/) && (col == 0 || RLENGTH - 1 < col)) col = RLENGTH - 1; next }
       /^  -/ && col && length($0) > col && substr($0, col, 1) == " " && substr($0, col - 1, 1) != " " {
         $0 = substr($0, 1, col) " " substr($0, col + 1) }
       { print }' "$1" "$1" |
    # A second usage line ("       povcodec CMD ...") as help2man's "  or:" continuation, so it
    # joins the SYNOPSIS instead of starting the DESCRIPTION.
    awk 'NR == 1 && /^Usage:/ { usage = 1; print; next }
         usage && /^       povcodec / { sub(/^       /, "   or: "); print; next }
         { usage = 0; print }'
}

# The commands' pages: help2man runs a wrapper named povcodec-CMD that prints its --help.
while IFS=$'\t' read -r cmd description; do
  "$povcodec" "$cmd" --help >"$tmp/$cmd.help"
  spaced "$tmp/$cmd.help" >"$tmp/$cmd.spaced"
  printf '#!/bin/sh\ncat "%s"\n' "$tmp/$cmd.spaced" >"$tmp/povcodec-$cmd"
  chmod +x "$tmp/povcodec-$cmd"
  help2man --no-info --section=1 --source="povcodec $version" --version-string="$version" \
    --manual="povcodec manual" --name="$(whatis "$description")" --include="$here/command.h2m" \
    --output="$tmp/povcodec-$cmd.1" "$tmp/povcodec-$cmd"
  pages+=("povcodec-$cmd.1")
done <"$tmp/commands"

# povcodec(1): the listing, and SEE ALSO naming every command's page.
{
  cat "$here/povcodec.h2m"
  echo "[SEE ALSO]"
  cut -f1 "$tmp/commands" | sed 's/.*/.BR povcodec-& (1),/'
  echo ".BR povray-povcodec (1),"
  echo ".BR povray (1)"
} >"$tmp/povcodec.h2m"
# The description: the first paragraph after the usage lines, joined.
top=$(awk '/^$/ { if (seen) exit; started = 1; next } started { printf "%s%s", seen ? " " : "", $0; seen = 1 }' "$tmp/help")
mkdir "$tmp/top"
spaced "$tmp/help" >"$tmp/help.spaced"
printf '#!/bin/sh\ncat "%s"\n' "$tmp/help.spaced" >"$tmp/top/povcodec"
chmod +x "$tmp/top/povcodec"
help2man --no-info --section=1 --source="povcodec $version" --version-string="$version" \
  --manual="povcodec manual" --name="$(whatis "${top:-povcodec}")" --include="$tmp/povcodec.h2m" \
  --output="$tmp/povcodec.1" "$tmp/top/povcodec"
pages+=(povcodec.1)

# Whole, and only the current commands' pages (a removed command's page goes).
mkdir -p "$out"
rm -f "$out"/*.1
for p in "${pages[@]}"; do mv "$tmp/$p" "$out/$p"; done
