# The bash completion (src/cli/completion/povcodec.bash), driven as bash drives it: COMP_WORDS
# and COMP_CWORD set, the completion function called, COMPREPLY checked. What it must offer is
# read here from the binary's --help too, so a command or option added there is checked here.
source "$SRC/tests/lib.sh"
source "$SRC/src/cli/completion/povcodec.bash"

# offers WORD...: the completion of the line "povcodec WORD..." (the last word the one being
# completed) into $TMP/offered, one a line, sorted.
offers() {
  COMP_WORDS=("$POVCODEC" "$@")
  COMP_CWORD=$#
  COMPREPLY=()
  _povcodec
  printf '%s\n' "${COMPREPLY[@]}" | sed '/^$/d' | sort >"$TMP/offered"
  checks=$((checks + 1))
}
# same_as EXPECTED_FILE WHAT: the offer is exactly EXPECTED_FILE's lines.
same_as() {
  sort "$1" | sed '/^$/d' >"$TMP/want"
  cmp -s "$TMP/want" "$TMP/offered" ||
    fail "$2: offered $(tr '\n' ' ' <"$TMP/offered"), expected $(tr '\n' ' ' <"$TMP/want")"
}
# has WORD WHAT / lacks WORD WHAT: WORD is (is not) among the offers.
has() { grep -qxF -- "$1" "$TMP/offered" || fail "$2: '$1' not offered (offered: $(tr '\n' ' ' <"$TMP/offered"))"; }
lacks() { grep -qxF -- "$1" "$TMP/offered" && fail "$2: '$1' offered"; return 0; }

complete -p povcodec | grep -q -- '-F _povcodec' || fail "the script does not register _povcodec for povcodec"

# The commands: exactly the Commands of --help, and those starting with what is typed.
"$POVCODEC" --help | awk '/^[A-Za-z].*:$/ { on = ($0 ~ /^Commands:/); next } on && /^  [a-z]/ { print $1 }' >"$TMP/commands"
[[ $(wc -l <"$TMP/commands") -ge 7 ]] || fail "povcodec --help lists $(wc -l <"$TMP/commands") commands"
offers ""
same_as "$TMP/commands" "povcodec <TAB>"
offers co
printf '%s\n' compare convert >"$TMP/co"
same_as "$TMP/co" "povcodec co<TAB>"
offers --
printf '%s\n' --help --version >"$TMP/top"
same_as "$TMP/top" "povcodec --<TAB>"

# Each command's options: every name its --help lists, and nothing else.
while IFS= read -r cmd; do
  "$POVCODEC" "$cmd" --help | grep -oE '^  -[^ ,]+(, -[^ ,]+)*' | sed 's/^  //; s/, /\n/g' >"$TMP/options"
  offers "$cmd" -
  same_as "$TMP/options" "povcodec $cmd -<TAB>"
done <"$TMP/commands"
offers convert --n
printf '%s\n' --no-clobber --no-sync >"$TMP/n"
same_as "$TMP/n" "povcodec convert --n<TAB>"

# Scheme names after --to and --from, as convert --help lists them.
printf '%s\n' legacy fs264 tuned16 oct24 tuned16-v1 >"$TMP/schemes"
offers convert in.ph out.ph --to ""
same_as "$TMP/schemes" "convert --to <TAB>"
offers convert in.ph out.ph --to f
printf '%s\n' fs264 >"$TMP/f"
same_as "$TMP/f" "convert --to f<TAB>"
offers convert in.ph out.ph --to = ""  # --to=<TAB>: bash splits the word at "="
same_as "$TMP/schemes" "convert --to=<TAB>"
offers info --from ""
printf '%s\n' auto legacy fs264 tuned16 oct24 tuned16-v1 >"$TMP/from"
same_as "$TMP/from" "info --from <TAB>"
offers scheme ""
same_as "$TMP/schemes" "scheme <TAB>"
# A choice of words (centre|edge), as for the schemes.
offers stats m.ph --legacy-decode ""
printf '%s\n' centre edge >"$TMP/decode"
same_as "$TMP/decode" "stats --legacy-decode <TAB>"

# --format values, for every command whose --help has --format.
while IFS= read -r cmd; do
  "$POVCODEC" "$cmd" --help | grep -qE '^  --format ' || continue
  offers "$cmd" --format ""
  has csv "$cmd --format <TAB>"
  has json "$cmd --format <TAB>"
  lacks --format "$cmd --format <TAB>"
  formats=$((${formats:-0} + 1))
done <"$TMP/commands"
[[ ${formats:-0} -ge 3 ]] || fail "only ${formats:-0} commands have --format"

# --codecs: the registry's names (bench --list), the last of a comma-separated list.
offers bench --codecs fs264-n
printf '%s\n' fs264-nearest >"$TMP/c"
same_as "$TMP/c" "bench --codecs fs264-n<TAB>"
offers bench --codecs legacy-edge,fs264-n
printf '%s\n' legacy-edge,fs264-nearest >"$TMP/c"
same_as "$TMP/c" "bench --codecs legacy-edge,fs264-n<TAB>"

# Files elsewhere: map arguments, and the value of an option that takes a file.
mkdir -p "$TMP/maps"
touch "$TMP/maps/glass.ph" "$TMP/maps/glass.exact" "$TMP/maps/mirror.ph"
printf '%s\n' "$TMP/maps/glass.exact" "$TMP/maps/glass.ph" >"$TMP/glass"
offers info "$TMP/maps/gl"
same_as "$TMP/glass" "info <file><TAB>"
offers convert "$TMP/maps/gl"
same_as "$TMP/glass" "convert <file><TAB>"
offers convert "$TMP/maps/glass.ph" out.ph --exact "$TMP/maps/gl"
same_as "$TMP/glass" "convert --exact <file><TAB>"
# After a flag, the next word is a file again, not the flag's (absent) value.
offers info --json "$TMP/maps/m"
printf '%s\n' "$TMP/maps/mirror.ph" >"$TMP/m"
same_as "$TMP/m" "info --json <file><TAB>"
finish
