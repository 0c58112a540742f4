# Shared helpers for the shell tests (sourced). Each test gets $POVCODEC (the binary), $SRC (the
# source tree) and $SCENE_MAPS (real POV-Ray maps rendered by the render_scenes fixture).
set -euo pipefail
: "${POVCODEC:?POVCODEC must name the povcodec binary}"
: "${SRC:?SRC must name the source tree}"
PY=/usr/bin/python3  # Debian's python: the one the test dependencies are installed for

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
failures=0
checks=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# run CMD...: runs it with stdout in $TMP/out, stderr in $TMP/err, exit code in $rc.
run() {
  set +e
  "$@" >"$TMP/out" 2>"$TMP/err"
  rc=$?
  set -e
  checks=$((checks + 1))
}

# expect CODE CMD...: runs CMD and checks its exit code.
expect() {
  local want=$1
  shift
  run "$@"
  if [[ $rc -ne $want ]]; then
    fail "$* exited $rc, expected $want; stderr: $(head -c 400 "$TMP/err")"
  fi
}

# expect_error CODE REGEX CMD...: exit code CODE and exactly one line on stderr matching REGEX.
expect_error() {
  local want=$1 pattern=$2
  shift 2
  expect "$want" "$@"
  local lines
  lines=$(wc -l <"$TMP/err")
  if [[ $lines -ne 1 ]]; then
    fail "$*: expected one line on stderr, got $lines: $(head -c 400 "$TMP/err")"
  elif ! grep -Eq -- "$pattern" "$TMP/err"; then
    fail "$*: stderr '$(cat "$TMP/err")' does not match '$pattern'"
  fi
}

# contains REGEX FILE: FILE has a line matching REGEX.
contains() {
  checks=$((checks + 1))
  grep -Eq -- "$1" "$2" || fail "$2 has no line matching '$1': $(head -c 600 "$2")"
}

# Ends the test: the plain closing line CTest logs, and the exit code.
finish() {
  echo "$((checks - failures)) passed, $failures failed"
  [[ $failures -eq 0 ]]
}
