# The man pages the build made from --help (src/cli/man/make_man_pages.sh into BUILD/man): one
# for povcodec and one per command --help lists, no other; every option of a command's --help
# in its page and every option of the page in --help; each page rendered by man without a
# warning (MANWIDTH=80 man --warnings -l).
source "$SRC/tests/lib.sh"
man_dir=$(dirname "$POVCODEC")/man
[[ -f $man_dir/povcodec.1 ]] || { fail "no $man_dir/povcodec.1: the build makes the man pages"; finish; exit 1; }

"$POVCODEC" --help | awk '/^[A-Za-z].*:$/ { on = ($0 ~ /^Commands:/); next } on && /^  [a-z]/ { print $1 }' >"$TMP/commands"
{ echo povcodec.1; sed 's/.*/povcodec-&.1/' "$TMP/commands"; } | sort >"$TMP/want-pages"
(cd "$man_dir" && ls -- *.1) | sort >"$TMP/pages"
cmp -s "$TMP/want-pages" "$TMP/pages" ||
  fail "man pages $(tr '\n' ' ' <"$TMP/pages")are not povcodec's and its commands' $(tr '\n' ' ' <"$TMP/want-pages")"
checks=$((checks + 1))

# The option names of a --help (its "  -o, --output-dir DIR ..." lines), one a line.
help_options() { grep -oE '^  -[^ ,]+(, -[^ ,]+)*' | sed 's/^  //; s/, /\n/g' | sort -u; }
# The option names of a page: the tags of its .TP paragraphs that start with a dash, roff's
# escapes (\fB, \fR, \- ...) removed.
page_options() {
  awk 'tag { print; tag = 0 } /^\.TP/ { tag = 1 }' "$1" |
    sed -e 's/\\f[BIRP]//g' -e 's/\\[/,]//g' -e 's/\\-/-/g' |
    awk '{ for (i = 1; i <= NF; i++) if ($i ~ /^-/) { sub(/,$/, "", $i); print $i } }' | sort -u
}
# same_options PAGE WHAT: the page's options are exactly those of --help on stdin.
same_options() {
  help_options >"$TMP/help-options"
  page_options "$1" >"$TMP/page-options"
  [[ -s $TMP/help-options ]] || fail "$2 --help: no options found"
  checks=$((checks + 1))
  comm -23 "$TMP/help-options" "$TMP/page-options" >"$TMP/only-help"
  comm -13 "$TMP/help-options" "$TMP/page-options" >"$TMP/only-page"
  [[ -s $TMP/only-help ]] && fail "$(basename "$1") lacks $2 --help's $(tr '\n' ' ' <"$TMP/only-help")"
  [[ -s $TMP/only-page ]] && fail "$(basename "$1") has options $2 --help does not: $(tr '\n' ' ' <"$TMP/only-page")"
  return 0
}

same_options "$man_dir/povcodec.1" povcodec < <("$POVCODEC" --help)
while IFS= read -r cmd; do
  page=$man_dir/povcodec-$cmd.1
  [[ -f $page ]] || continue
  same_options "$page" "povcodec $cmd" < <("$POVCODEC" "$cmd" --help)
  # NAME: "povcodec-CMD \- what it does", for whatis and apropos.
  contains "^povcodec-$cmd \\\\- [a-z]" "$page"
done <"$TMP/commands"
contains '^\.BR povcodec-convert \(1\),' "$man_dir/povcodec.1"  # SEE ALSO names the commands' pages

# Rendered by man: no warning from groff or man at 80 columns.
# (packaging/povray-povcodec.1, the patched POV-Ray's page, is written by hand.)
for page in "$man_dir"/*.1 "$SRC/packaging/povray-povcodec.1"; do
  MANWIDTH=80 man --warnings -l "$page" >"$TMP/rendered" 2>"$TMP/warnings" || fail "man -l $page failed"
  [[ -s $TMP/warnings ]] && fail "man --warnings -l $(basename "$page"): $(head -n 3 "$TMP/warnings")"
  [[ $(wc -l <"$TMP/rendered") -gt 10 ]] || fail "man -l $(basename "$page") rendered $(wc -l <"$TMP/rendered") lines"
  checks=$((checks + 1))
done
finish
