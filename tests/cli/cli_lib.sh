# Shared by the CLI test scripts (sourced): a scratch folder, counters and checks.
# Expects GPRMAP to be set.
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
passed=0
failed=0

ok() { passed=$((passed + 1)); echo "ok: $1"; }
bad() { failed=$((failed + 1)); echo "FAILED: $1"; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }

# expect_failure RC NAME EXPECTED_SUBSTRING ARGS... : exit code RC, exactly one stderr line with
# the substring, and no output file at $WORK/out.out
expect_failure() {
  local want_rc="$1" name="$2" expected="$3"
  shift 3
  rm -f "$WORK/out.out"
  "$GPRMAP" "$@" >"$WORK/stdout" 2>"$WORK/stderr"
  local rc=$?
  local lines
  lines=$(wc -l <"$WORK/stderr")
  if [ "$rc" -eq "$want_rc" ] && [ "$lines" -eq 1 ] && grep -qF -- "$expected" "$WORK/stderr" &&
     [ ! -e "$WORK/out.out" ] && ! ls -A "$WORK" | grep -q '\.tmp-\|\.partial-'; then
    ok "$name"
  else
    bad "$name (rc=$rc, $lines stderr lines: $(cat "$WORK/stderr"))"
  fi
}
# expect_error NAME EXPECTED_SUBSTRING ARGS... : bad input (exit code 1).
expect_error() { expect_failure 1 "$@"; }
# expect_usage_error NAME EXPECTED_SUBSTRING ARGS... : a command line CLI11 rejects (exit code 2).
expect_usage_error() { expect_failure 2 "$@"; }

model() {  # model NAME BODY: writes a model file into $WORK
  printf '%s\n' "$2" >"$WORK/$1"
}
