# The README and docs/ against the code: the committed docs/stats.csv is what the code prints
# now (tools/docs.sh, the recipe `tools/dev.sh docs` runs); the package list of docs/testing.md
# is dev.sh's; every command --help lists has a section in docs/commands.md whose synopsis has
# every option of its --help, and every option there exists; every command has its line in
# the README; no command line hides POV-Ray's errors; no user-facing text points at the
# developers' shared notes. (The pages' terminal sessions are run by tests/cli/examples.sh.)
source "$SRC/tests/lib.sh"

# docs/stats.csv, byte for byte (the other deterministic files take minutes or depend on the
# matplotlib version: tools/docs.sh says how each is made).
bash "$SRC/tools/docs.sh" "$(dirname "$POVCODEC")" "$SCENE_MAPS" "$TMP" stats.csv >"$TMP/stats.csv"
cmp -s "$TMP/stats.csv" "$SRC/docs/stats.csv" ||
  fail "docs/stats.csv is not what the code prints (remake it: ./tools/dev.sh docs): $(diff "$SRC/docs/stats.csv" "$TMP/stats.csv" | head -n 6)"

# The package list: the backquoted names of the docs/testing.md paragraph that names
# `tools/dev.sh packages`, against what that prints.
bash "$SRC/tools/dev.sh" packages | sort >"$TMP/dev-packages"
awk '/`tools\/dev.sh packages` prints/ { on = 1; next } on && /^$/ { exit } on' "$SRC/docs/testing.md" |
  awk '{ last = sub(/What for:.*/, ""); print } last { exit }' |
  grep -o '`[^`]*`' | tr -d '`' | sort >"$TMP/readme-packages"
[[ -s "$TMP/readme-packages" ]] || fail "docs/testing.md: no package list after '\`tools/dev.sh packages\` prints'"
cmp -s "$TMP/dev-packages" "$TMP/readme-packages" ||
  fail "docs/testing.md's package list is not dev.sh's: $(diff "$TMP/dev-packages" "$TMP/readme-packages" | grep '^[<>]' | tr '\n' ' ')"

# Synopses: the first code block after the command's heading in docs/commands.md ("## NAME"
# or "## NAME: ..."). The commands are those povcodec --help lists.
synopsis() {
  awk -v h="## $1" '$0 == h || index($0, h ":") == 1 { on = 1; next }
    on && /^```/ { if (inblock) exit; inblock = 1; next }
    inblock' "$SRC/docs/commands.md"
}
"$POVCODEC" --help | awk '/^[A-Za-z].*:$/ { on = ($0 ~ /^Commands:/); next } on && /^  [a-z]/ { print $1 }' >"$TMP/commands"
[[ $(wc -l <"$TMP/commands") -ge 7 ]] || fail "povcodec --help lists $(wc -l <"$TMP/commands") commands"
while IFS= read -r sub; do
  # The README's line for it, linking its section.
  grep -qE "^\| \[\`$sub\`\]\(docs/commands.md#$sub[a-z-]*\) \|" "$SRC/README.md" ||
    fail "README: no line for $sub linking docs/commands.md#$sub"
  synopsis "$sub" >"$TMP/synopsis"
  grep -q "^povcodec $sub" "$TMP/synopsis" || { fail "docs/commands.md: no synopsis block for $sub"; continue; }
  "$POVCODEC" "$sub" --help >"$TMP/help"
  # Option lines of the help (src/cli/help.cpp): "  -j, --jobs N ..." or "  --to legacy|...".
  grep -oE '^  -[A-Za-z0-9-]+(, --[a-z0-9-]+)?' "$TMP/help" | sed 's/^  //; s/, /,/' | while IFS= read -r names; do
    [[ $names == -h,--help ]] && continue
    found=0
    IFS=, read -ra each <<<"$names"
    for n in "${each[@]}"; do
      grep -qE -- "(^|[^a-z-])$n([^a-z-]|$)" "$TMP/synopsis" && found=1
    done
    ((found)) || echo "$names"
  done >"$TMP/missing"
  [[ -s "$TMP/missing" ]] && fail "docs/commands.md's $sub synopsis lacks $(tr '\n' ' ' <"$TMP/missing")"
  grep -oE -- '(^|[^a-z-])--[a-z][a-z-]*' "$TMP/synopsis" | sed 's/^[^-]//' | sort -u |
    while IFS= read -r opt; do grep -qE -- "(^|[ ,])$opt( |$)" "$TMP/help" || echo "$opt"; done >"$TMP/stale"
  [[ -s "$TMP/stale" ]] && fail "docs/commands.md's $sub synopsis names options $sub --help does not have: $(tr '\n' ' ' <"$TMP/stale")"
  checks=$((checks + 1))
done <"$TMP/commands"

# No command line in the README or docs/ hides POV-Ray's messages: -GA (all console streams
# off) turns a parse error such as an unknown direction_code into "Cannot parse input".
if grep -nE -- '(^|[ `])[-+]GA([ `]|$)' "$SRC/README.md" "$SRC"/docs/*.md >"$TMP/ga"; then
  fail "-GA in a command line: $(head -n 3 "$TMP/ga")"
fi
checks=$((checks + 1))

# Every relative link of the README and docs/ names a file that is there.
for page in "$SRC/README.md" "$SRC"/docs/*.md; do
  { grep -oE '\]\([^)#]+' "$page" || true; } | sed 's/^](//' | { grep -vE '^[a-z]+:' || true; } | while IFS= read -r target; do
    file=$(realpath -m "$(dirname "$page")/$target")
    [[ -e $file ]] || echo "${page#"$SRC"/}: $target"
  done
done >"$TMP/links"
[[ -s $TMP/links ]] && fail "links to nothing: $(head -n 5 "$TMP/links" | tr '\n' ' ')"
checks=$((checks + 1))

# Users never see the developers' notes (../shared): README, docs/, --help, installed headers.
while IFS= read -r sub; do "$POVCODEC" "$sub" --help; done <"$TMP/commands" >"$TMP/helps"
if grep -rnE 'shared/|FORMAT\.md' "$SRC/README.md" "$SRC/docs"/*.md "$TMP/helps" "$SRC/src/core/include" >"$TMP/shared"; then
  fail "points at the shared notes: $(head -n 3 "$TMP/shared")"
fi
checks=$((checks + 1))
finish
