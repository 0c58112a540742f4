# The terminal sessions of the README and docs/ (their ```console blocks): every command runs
# and prints what the page says it prints (tests/cli/doc_examples.py says how a block reads).
source "$SRC/tests/lib.sh"
run "$PY" "$SRC/tests/cli/doc_examples.py" "$POVCODEC" "$SRC"
cat "$TMP/out" "$TMP/err"
[[ $rc -eq 0 ]] || fail "doc_examples.py exited $rc"
finish
