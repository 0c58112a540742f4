# The README and docs/ against the code: the committed docs/stats.csv is what the code prints
# now (tools/docs.sh, the recipe `tools/dev.sh docs` runs); the README's package list is
# dev.sh's; every option a subcommand's --help lists is in the README's synopsis of that
# subcommand, and every option there exists; no user-facing text points at the developers'
# shared notes.
source "$SRC/tests/lib.sh"

# docs/stats.csv, byte for byte (the other deterministic files take minutes or depend on the
# matplotlib version: tools/docs.sh says how each is made).
bash "$SRC/tools/docs.sh" "$(dirname "$POVCODEC")" "$SCENE_MAPS" "$TMP" stats.csv >"$TMP/stats.csv"
cmp -s "$TMP/stats.csv" "$SRC/docs/stats.csv" ||
  fail "docs/stats.csv is not what the code prints (remake it: ./tools/dev.sh docs): $(diff "$SRC/docs/stats.csv" "$TMP/stats.csv" | head -n 6)"

# The package list: the backquoted names of the README paragraph that names `tools/dev.sh
# packages`, against what that prints.
bash "$SRC/tools/dev.sh" packages | sort >"$TMP/dev-packages"
awk '/`tools\/dev.sh packages` prints/ { on = 1; next } on && /^$/ { exit } on' "$SRC/README.md" |
  awk '{ last = sub(/What for:.*/, ""); print } last { exit }' |
  grep -o '`[^`]*`' | tr -d '`' | sort >"$TMP/readme-packages"
[[ -s "$TMP/readme-packages" ]] || fail "README: no package list after '\`tools/dev.sh packages\` prints'"
cmp -s "$TMP/dev-packages" "$TMP/readme-packages" ||
  fail "README's package list is not dev.sh's: $(diff "$TMP/dev-packages" "$TMP/readme-packages" | grep '^[<>]' | tr '\n' ' ')"

# Synopses: the first code block after the subcommand's heading ("### NAME" or "### NAME: ...").
synopsis() {
  awk -v h="### $1" '$0 == h || index($0, h ":") == 1 { on = 1; next }
    on && /^```/ { if (inblock) exit; inblock = 1; next }
    inblock' "$SRC/README.md"
}
for sub in convert info compare scheme stats bench render; do
  synopsis "$sub" >"$TMP/synopsis"
  grep -q "^povcodec $sub" "$TMP/synopsis" || { fail "README: no synopsis block for $sub"; continue; }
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
  [[ -s "$TMP/missing" ]] && fail "README's $sub synopsis lacks $(tr '\n' ' ' <"$TMP/missing")"
  grep -oE -- '(^|[^a-z-])--[a-z][a-z-]*' "$TMP/synopsis" | sed 's/^[^-]//' | sort -u |
    while IFS= read -r opt; do grep -qE -- "(^|[ ,])$opt( |$)" "$TMP/help" || echo "$opt"; done >"$TMP/stale"
  [[ -s "$TMP/stale" ]] && fail "README's $sub synopsis names options $sub --help does not have: $(tr '\n' ' ' <"$TMP/stale")"
  checks=$((checks + 1))
done

# Users never see the developers' notes (../shared): README, docs/, --help, installed headers.
for sub in convert info compare scheme stats bench render; do "$POVCODEC" "$sub" --help; done >"$TMP/helps"
if grep -rnE 'shared/|FORMAT\.md' "$SRC/README.md" "$SRC/docs"/*.md "$TMP/helps" "$SRC/src/core/include" >"$TMP/shared"; then
  fail "points at the shared notes: $(head -n 3 "$TMP/shared")"
fi
checks=$((checks + 1))
finish
