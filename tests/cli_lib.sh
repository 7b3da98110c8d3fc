# Helpers the command-line tests share; sourced by tests/cli_*.sh, which count `failures`.

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# run_expect CODE PATTERN CMD...: CMD exits with CODE and its stdout+stderr matches the ERE PATTERN.
run_expect() {
  local want=$1 pattern=$2
  shift 2
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [ "$rc" -ne "$want" ]; then
    fail "expected exit $want, got $rc: $*"$'\n'"$out"
  elif [ -n "$pattern" ] && ! grep -Eq -- "$pattern" <<<"$out"; then
    fail "output of '$*' does not match /$pattern/:"$'\n'"$out"
  fi
}
