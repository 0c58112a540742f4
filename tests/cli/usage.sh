# --help and --version on stdout with exit 0; usage errors one line on stderr with exit 2 that
# name the mistake (the reproductions of issue 26 are cases here).
source "$SRC/tests/lib.sh"
commands="convert info compare scheme stats bench render"
expect 0 "$POVCODEC" --version
contains "^povcodec [0-9]+\.[0-9]+\.[0-9]+$" "$TMP/out"
expect 0 "$POVCODEC" -V
contains "^povcodec [0-9]+\.[0-9]+\.[0-9]+$" "$TMP/out"
expect 0 "$POVCODEC" --help
for sub in $commands; do
  contains "^  $sub " "$TMP/out"
done
contains "^Usage: povcodec COMMAND" "$TMP/out"
contains "^Exit codes" "$TMP/out"
contains "^  2  usage error" "$TMP/out"
contains "^Examples:" "$TMP/out"
cp "$TMP/out" "$TMP/help.txt"
expect 0 "$POVCODEC" help
cmp -s "$TMP/out" "$TMP/help.txt" || fail "povcodec help differs from povcodec --help"

# Every command's help: a Usage line, options with their dashes (help2man reads both), an
# Examples section, 80 columns when not on a terminal, and no CLI11 wording.
for sub in $commands; do
  expect 0 "$POVCODEC" "$sub" --help
  contains "^Usage: povcodec $sub " "$TMP/out"
  contains "^Options:" "$TMP/out"
  contains "^  -h, --help " "$TMP/out"
  contains "^Examples:" "$TMP/out"
  contains "^  povcodec $sub" "$TMP/out"
  [[ -s "$TMP/err" ]] && fail "$sub --help wrote to stderr"
  wide=$(awk 'length > 80' "$TMP/out")
  [[ -z $wide ]] || fail "$sub --help is wider than 80 columns: $(head -c 300 <<<"$wide")"
  if grep -nE 'ENUM|TEXT|NUMBER|UINT|FLOAT|->|OR \{|REQUIRED|\{[a-z0-9]+,|Excludes:|Needs:' "$TMP/out" >"$TMP/internal"; then
    fail "$sub --help shows CLI11's text: $(head -c 300 "$TMP/internal")"
  fi
  cp "$TMP/out" "$TMP/sub.txt"
  expect 0 "$POVCODEC" help "$sub"
  cmp -s "$TMP/out" "$TMP/sub.txt" || fail "povcodec help $sub differs from povcodec $sub --help"
done
# Choices in words.
expect 0 "$POVCODEC" convert --help
contains "^  --legacy-decode centre\|edge( |$)" "$TMP/out"
contains "^  --to legacy\|fs264\|tuned16\|oct24( |$)" "$TMP/out"
# The width follows the terminal only on a terminal: under script(1) with 60 columns, lines fit.
if command -v script >/dev/null; then
  script -qec "stty cols 60; \"$POVCODEC\" convert --help" /dev/null >"$TMP/tty.txt" 2>&1 || true
  wide=$(tr -d '\r' <"$TMP/tty.txt" | awk 'length > 60')
  [[ -z $wide ]] || fail "convert --help on a 60-column terminal: $(head -c 200 <<<"$wide")"
fi

# Errors name the mistake, point to the command's own --help, exit 2.
M=$SCENE_MAPS/mirror.ph
expect_error 2 "^povcodec: a command is required; see povcodec --help$" "$POVCODEC"
expect_error 2 "^povcodec: unknown command 'nosuch'; see povcodec --help$" "$POVCODEC" nosuch
expect_error 2 "^povcodec: unknown command 'covnert' \(did you mean 'convert'\?\); see povcodec --help$" \
  "$POVCODEC" covnert a.ph b.ph
expect_error 2 "^povcodec: unknown command 'covnert' \(did you mean 'convert'\?\)" "$POVCODEC" help covnert
expect_error 2 "^povcodec: unknown option '--versoin' \(did you mean '--version'\?\); see povcodec --help$" \
  "$POVCODEC" --versoin
expect_error 2 "^povcodec: unknown option '--bogus'; see povcodec info --help$" "$POVCODEC" info --bogus x.ph
expect_error 2 "^povcodec: unknown option '--too' \(did you mean '--to'\?\); see povcodec convert --help$" \
  "$POVCODEC" convert "$M" "$TMP/b.ph" --too fs264
[[ ! -e "$TMP/b.ph" ]] || fail "a usage error wrote an output"
expect_error 2 "^povcodec: unknown option '--max-angel' \(did you mean '--max-angle'\?\); see povcodec compare --help$" \
  "$POVCODEC" compare --max-angel 1
expect_error 2 "^povcodec: unknown option '--max-angel' \(did you mean '--max-angle'\?\)" \
  "$POVCODEC" compare "$M" "$M" --max-angel=1
expect_error 2 "^povcodec: missing operand B \(usage: povcodec compare \[OPTIONS\] A B\); see povcodec compare --help$" \
  "$POVCODEC" compare "$M"
expect_error 2 "^povcodec: missing operand A " "$POVCODEC" compare
expect_error 2 "^povcodec: missing operand IN OUT .*; see povcodec convert --help$" "$POVCODEC" convert --to fs264
expect_error 2 "^povcodec: missing operand MAP .*; see povcodec info --help$" "$POVCODEC" info
expect_error 2 "^povcodec: missing operand SCHEME .*; see povcodec scheme --help$" "$POVCODEC" scheme
expect_error 2 "^povcodec: missing option --to legacy\|fs264\|tuned16\|oct24; see povcodec convert --help$" \
  "$POVCODEC" convert "$M" "$TMP/b.ph"
expect_error 2 "^povcodec: invalid value 'middle' for --legacy-decode \(choose centre\|edge\); see povcodec convert --help$" \
  "$POVCODEC" convert "$M" "$TMP/b.ph" --to fs264 --legacy-decode middle
expect_error 2 "^povcodec: invalid value 'fs263' for --to \(choose legacy\|fs264\|tuned16\|oct24\)" \
  "$POVCODEC" convert "$M" "$TMP/b.ph" --to fs263
expect_error 2 "^povcodec: option --to needs a value" "$POVCODEC" convert "$M" "$TMP/b.ph" --to
expect_error 2 "^povcodec: unexpected operand 'extra' \(usage: povcodec compare \[OPTIONS\] A B\)" \
  "$POVCODEC" compare "$M" "$M" extra
# No CLI11 wording in any of them.
for args in "convert a b --too x" "compare --max-angel 1" "--versoin" "info" "compare a"; do
  run "$POVCODEC" $args
  if grep -qE 'is required|not expected|subcommand|ENUM|OR \{' "$TMP/err"; then
    fail "povcodec $args: CLI11 wording: $(cat "$TMP/err")"
  fi
done
finish
