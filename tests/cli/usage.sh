# --help and --version on stdout with exit 0; usage errors one line on stderr with exit 2.
source "$SRC/tests/lib.sh"
expect 0 "$POVCODEC" --version
contains "^povcodec [0-9]+\.[0-9]+\.[0-9]+$" "$TMP/out"
expect 0 "$POVCODEC" --help
for sub in convert info compare scheme stats bench render; do
  contains "^  $sub " "$TMP/out"
done
cp "$TMP/out" "$TMP/help.txt"
for sub in convert info compare scheme stats bench render; do
  expect 0 "$POVCODEC" "$sub" --help
  contains "^Usage: .*$sub" "$TMP/out"
  [[ -s "$TMP/err" ]] && fail "$sub --help wrote to stderr"
done
expect_error 2 "^povcodec: .*" "$POVCODEC"
expect_error 2 "^povcodec: .*nosuch" "$POVCODEC" nosuch
expect_error 2 "^povcodec: .*--bogus" "$POVCODEC" info --bogus x.ph
finish
