#!/usr/bin/env bash
# The command line as a hostile user meets it, with real processes, signals and file-system
# failures: every exit code of the README table, relative paths, names that would escape their
# folder, two writers on one directory, interrupted runs and sweeps, stale temporaries, resume.
#   tests/cli_robustness.sh MAMBOSIM SOURCE_DIR WORK_DIR [GROUP...]
# Groups (default all): paths names sizes lock signals stale merge resume io codes
set -u
MAMBOSIM=$1 SRC=$2 WORK=$3
shift 3
groups=${*:-paths names sizes lock signals stale merge resume io codes}
rm -rf "$WORK" && mkdir -p "$WORK"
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

# in_dir DIR CMD...: CMD run in DIR (run_expect runs its command in a subshell: the cd stays there).
in_dir() {
  cd "$1" || return 99
  shift
  "$@"
}

# A temporary of any process left in DIR (there must be none after a command ends).
no_temporaries() {
  local left
  left=$(find "$1" -name '*.tmp.*' 2>/dev/null)
  [ -z "$left" ] || fail "temporaries left in $1: $left"
}

# A sweep of N hover runs of D seconds each (1 s of hover flies in ~2 ms of CPU).
write_sweep() {  # FILE NAME RUNS DURATION
  local seeds=""
  for ((i = 1; i <= $3; ++i)); do seeds+="${seeds:+, }$i"; done
  cat >"$1" <<EOF
name: $2
scenario: $SRC/scenarios/hover.yaml
controller: pid
overrides: {duration: $4, output.decimation: 50}
grid:
  sensor.seed: [$seeds]
EOF
}

# signal_expect SIGNAL PID CODE WHAT: send SIGNAL to the background job PID; it must exit with CODE.
signal_expect() {
  kill -"$1" "$2"
  wait "$2"
  local rc=$?
  [ "$rc" -eq "$3" ] || fail "$4: exit $rc after SIG$1, expected $3"
}

# Wait until FILE exists (up to ~10 s).
wait_for() {
  for _ in $(seq 200); do [ -e "$1" ] && return 0; sleep 0.05; done
  fail "timed out waiting for $1"
  return 1
}

for group in $groups; do
  case $group in
  paths)
    # A scenario, sweep or baseline given relative to another working directory.
    run_expect 0 "ok" in_dir "$SRC/scenarios" "$MAMBOSIM" validate paper_lemniscate.yaml --controller tgelqr
    run_expect 0 "stable: yes" in_dir "$SRC/scenarios" "$MAMBOSIM" gains paper_lemniscate.yaml --controller tgelqr
    run_expect 0 "completed" in_dir "$SRC/scenarios" "$MAMBOSIM" run hover.yaml --controller pid --set duration=1 \
      --out "$WORK/rel"
    [ -f "$WORK/rel/metrics.json" ] || fail "run from scenarios/: no metrics.json"
    run_expect 0 "1 cases: no regression" in_dir "$SRC/tests" "$MAMBOSIM" regress baselines/pid_hover.yaml
    run_expect 0 "1 cases: no regression" in_dir "$SRC/tests/baselines" "$MAMBOSIM" regress pid_hover.yaml
    # --update on a case that does not complete writes nothing, and no row claims otherwise.
    mkdir -p "$WORK/upd"
    sed -e "s#^scenario: .*#scenario: $SRC/scenarios/hover.yaml#" -e 's#^controller: pid#controller: pid\noverrides: {initial_state.position_offset: [0, 0, 100]}#' \
      "$SRC/tests/baselines/pid_hover.yaml" >"$WORK/upd/case.yaml"
    cp "$WORK/upd/case.yaml" "$WORK/upd/before.yaml"
    out=$("$MAMBOSIM" regress "$WORK/upd/case.yaml" --update 2>&1)
    rc=$?
    [ "$rc" -eq 1 ] || fail "regress --update of a failing case: exit $rc"$'\n'"$out"
    grep -q "  updated" <<<"$out" && fail "regress --update of a failing case says 'updated':"$'\n'"$out"
    cmp -s "$WORK/upd/case.yaml" "$WORK/upd/before.yaml" || fail "regress --update rewrote a failing case"
    ;;
  names)
    # Names become output directories: one path component, nothing else.
    mkdir -p "$WORK/names" && cd "$WORK/names" || exit 1
    run_expect 2 "name: '\.\./\.\./x' must not contain '/'" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set 'name=../../x'
    run_expect 2 "name: '/abs' must not contain '/'" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set 'name=/abs'
    run_expect 2 "name: '\.\.' must not contain '\.\.'" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set 'name=..'
    run_expect 2 "name: must not contain control characters \(byte 0x0A" \
      "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set 'name="a\nb"'
    run_expect 2 "controller.name: .* must not contain '/'" \
      "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set 'controller.name=../up'
    write_sweep "$WORK/names/s.yaml" "../../x" 1 1
    run_expect 2 "s.yaml:1: name: '\.\./\.\./x' must not contain '/'" "$MAMBOSIM" sweep "$WORK/names/s.yaml" --quiet
    [ -z "$(ls -A "$WORK/names" | grep -v '^s.yaml$')" ] || fail "a rejected name wrote: $(ls -A "$WORK/names")"
    [ -e "$WORK/x" ] && fail "a name escaped its folder: $WORK/x"
    cd "$WORK" || exit 1
    ;;
  sizes)
    run_expect 2 "duration: expected a number in \(0, 3600\], got 1e17" \
      "$MAMBOSIM" reference "$SRC/scenarios/hover.yaml" --set duration=1e17 --out "$WORK/ref"
    run_expect 2 "duration: expected a number in \(0, 3600\]" "$MAMBOSIM" bench "$SRC/scenarios/hover.yaml" --set duration=1e308
    run_expect 2 "at most 1e\+07 fit one run" \
      "$MAMBOSIM" validate "$SRC/scenarios/hover.yaml" --set control_period=1e-5 --set duration=101
    [ -e "$WORK/ref" ] && fail "a rejected reference wrote $WORK/ref"
    out=$("$MAMBOSIM" sweep "$SRC/scenarios/sweeps/lqr_weights.yaml" --jobs -1 2>&1)
    rc=$?
    [ "$rc" -eq 2 ] && [ "${#out}" -lt 300 ] && grep -q "jobs" <<<"$out" || fail "--jobs -1: exit $rc, '$out'"
    run_expect 2 "shard.*must not be empty" "$MAMBOSIM" sweep "$SRC/scenarios/sweeps/lqr_weights.yaml" --shard "" --dry-run
    run_expect 2 "repeats" "$MAMBOSIM" bench --repeats 100000000
    ;;
  lock)
    # Two real processes on one directory: the second is refused while the first writes.
    write_sweep "$WORK/lock.yaml" lock 8 600
    "$MAMBOSIM" sweep "$WORK/lock.yaml" --out "$WORK/lock" --jobs 1 --quiet >/dev/null 2>&1 &
    first=$!
    wait_for "$WORK/lock/.mambosim.lock"
    run_expect 4 "lock is being written by another mambosim process \(pid $first\)" \
      "$MAMBOSIM" sweep "$WORK/lock.yaml" --out "$WORK/lock" --resume --quiet
    run_expect 4 "being written by another mambosim process" \
      "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/lock" --quiet
    run_expect 4 "being written by another mambosim process" \
      "$MAMBOSIM" reference "$SRC/scenarios/hover.yaml" --out "$WORK/lock"
    signal_expect TERM "$first" 143 "the locking sweep"
    [ -e "$WORK/lock/.mambosim.lock" ] && fail "lock file left after the sweep ended"
    no_temporaries "$WORK/lock"
    [ -e "$WORK/lock/metrics.json" ] && fail "a refused run wrote into the sweep directory"
    ;;
  signals)
    # SIGINT in a run: exit 130, no temporaries, no partial output set.
    "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=3600 --out "$WORK/sig-run" --quiet >/dev/null 2>&1 &
    pid=$!
    wait_for "$WORK/sig-run/timeseries.csv.tmp.$pid"
    signal_expect INT "$pid" 130 "run"
    no_temporaries "$WORK/sig-run"
    [ -e "$WORK/sig-run/metrics.json" ] || [ -e "$WORK/sig-run/timeseries.csv" ] && fail "SIGINT'ed run left outputs"
    # A FIFO as the scenario no longer blocks at all: it is refused before it is opened for
    # reading (bad input, exit 2), so there is nothing to interrupt.
    mkfifo "$WORK/fifo.yaml"
    run_expect 2 "a FIFO" timeout 10 "$MAMBOSIM" validate "$WORK/fifo.yaml"
    # SIGINT in a sweep: finished rows kept in the journal, --resume completes the same summary.
    write_sweep "$WORK/sig.yaml" sig 12 100
    "$MAMBOSIM" sweep "$WORK/sig.yaml" --out "$WORK/sig-sweep" --jobs 1 --save-runs --quiet >/dev/null 2>&1 &
    pid=$!
    wait_for "$WORK/sig-sweep/runs/0001/metrics.json"
    signal_expect INT "$pid" 130 "sweep"
    no_temporaries "$WORK/sig-sweep"
    rows=$(($(wc -l <"$WORK/sig-sweep/journal.csv") - 1))
    { [ "$rows" -ge 2 ] && [ "$rows" -lt 12 ]; } || fail "SIGINT'ed sweep journal holds $rows rows (expected 2..11)"
    run_expect 0 "" "$MAMBOSIM" sweep "$WORK/sig.yaml" --out "$WORK/sig-sweep" --resume --quiet
    run_expect 0 "" "$MAMBOSIM" sweep "$WORK/sig.yaml" --out "$WORK/sig-whole" --quiet
    cmp -s "$WORK/sig-sweep/summary.csv" "$WORK/sig-whole/summary.csv" ||
      fail "interrupted + resumed summary.csv differs from an uninterrupted one"
    ;;
  stale)
    # Temporaries of dead processes go on the next run into the folder; a live one's stay.
    mkdir -p "$WORK/stale"
    echo partial >"$WORK/stale/timeseries.csv.tmp.999999999"
    echo partial >"$WORK/stale/metrics.json.tmp.$$"
    echo 999999999 >"$WORK/stale/.mambosim.lock"  # left by a kill -9: nobody holds its flock
    run_expect 0 "" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/stale" --quiet
    [ -e "$WORK/stale/timeseries.csv.tmp.999999999" ] && fail "a dead process's temporary was not removed"
    [ -e "$WORK/stale/metrics.json.tmp.$$" ] || fail "a live process's temporary was removed"
    [ -e "$WORK/stale/.mambosim.lock" ] && fail "the lock file outlived the run"
    ;;
  merge)
    # merge never replaces another sweep; re-merging the same sweep keeps what DIR had.
    write_sweep "$WORK/ma.yaml" ma 4 1
    write_sweep "$WORK/mb.yaml" mb 2 1
    for k in 1 2; do "$MAMBOSIM" sweep "$WORK/ma.yaml" --shard $k/2 --out "$WORK/ma-$k" --quiet; done
    "$MAMBOSIM" sweep "$WORK/mb.yaml" --out "$WORK/other" --quiet
    cp "$WORK/other/summary.csv" "$WORK/other-summary.csv"
    run_expect 2 "--out holds a different sweep" "$MAMBOSIM" merge "$WORK/ma-1" "$WORK/ma-2" --out "$WORK/other"
    cmp -s "$WORK/other/summary.csv" "$WORK/other-summary.csv" || fail "merge replaced another sweep's summary"
    run_expect 2 "--out is shard 2/2" "$MAMBOSIM" merge "$WORK/ma-1" --out "$WORK/ma-2"
    run_expect 1 "2 of 4 runs" "$MAMBOSIM" merge "$WORK/ma-1" --out "$WORK/merged"
    run_expect 0 "4 of 4 runs" "$MAMBOSIM" merge "$WORK/ma-1" "$WORK/ma-2" --out "$WORK/merged"
    "$MAMBOSIM" sweep "$WORK/ma.yaml" --out "$WORK/ma-whole" --quiet
    cmp -s "$WORK/merged/summary.csv" "$WORK/ma-whole/summary.csv" || fail "re-merged summary differs from unsharded"
    ;;
  resume)
    # A journal row that is not its run's (edited parameters) is not taken into summary.csv.
    write_sweep "$WORK/rs.yaml" rs 3 1
    "$MAMBOSIM" sweep "$WORK/rs.yaml" --out "$WORK/rs" --quiet
    cp "$WORK/rs/summary.csv" "$WORK/rs-summary.csv"
    sed -i 's/^1,2,/1,7,/' "$WORK/rs/journal.csv"
    run_expect 0 "the row of run 1 has sensor.seed=7, which is not that run's value" \
      "$MAMBOSIM" sweep "$WORK/rs.yaml" --out "$WORK/rs" --resume
    cmp -s "$WORK/rs/summary.csv" "$WORK/rs-summary.csv" || fail "an edited journal row reached summary.csv"
    sed -i 's/^2,3,/2,9,/' "$WORK/rs/journal.csv"
    run_expect 1 "run 2 has sensor.seed=9" "$MAMBOSIM" merge "$WORK/rs" --out "$WORK/rs-merged"
    ;;
  io)
    # I/O failures are exit 4, with the file and the reason.
    run_expect 4 "I/O error: .*/sys/mambosim-test.*Operation not permitted" \
      "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out /sys/mambosim-test --quiet
    # Disk full, as root: a file-size limit makes write(2) fail (EFBIG) once the file reaches it.
    out=$(trap '' XFSZ; ulimit -f 64; "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --out "$WORK/full" --quiet 2>&1)
    rc=$?
    [ "$rc" -eq 4 ] && grep -q "timeseries.csv.tmp.*File too large" <<<"$out" || fail "write beyond the limit: exit $rc, $out"
    no_temporaries "$WORK/full"
    [ -e "$WORK/full/metrics.json" ] && fail "a failed write left metrics.json"
    # In a sweep with --save-runs, a run whose outputs cannot be written is io_error (exit 4),
    # and --resume flies it again.
    write_sweep "$WORK/io.yaml" io 3 1
    mkdir -p "$WORK/io/runs" && echo "in the way" >"$WORK/io/runs/0001"
    run_expect 4 "" "$MAMBOSIM" sweep "$WORK/io.yaml" --out "$WORK/io" --save-runs --quiet
    grep -q "^1,2,io_error," "$WORK/io/summary.csv" || fail "unwritable run not io_error: $(cat "$WORK/io/summary.csv")"
    rm "$WORK/io/runs/0001"
    run_expect 0 "3 runs, 1 run now, 2 already done; 3 completed" "$MAMBOSIM" sweep "$WORK/io.yaml" --out "$WORK/io" --save-runs --resume
    [ -f "$WORK/io/runs/0001/metrics.json" ] || fail "--resume did not re-fly the io_error run"
    ;;
  codes)
    # One command per exit code of the README table (4, 130 and 143 are above).
    run_expect 0 "completed" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/c0"
    run_expect 1 "diverged" "$MAMBOSIM" run "$SRC/scenarios/paper_lemniscate.yaml" \
      --set termination.max_position=0.001 --out "$WORK/c1"
    run_expect 2 "duration: expected a number" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=abc
    run_expect 2 "cannot open" "$MAMBOSIM" validate "$WORK/no-such.yaml"
    ;;
  *) fail "unknown group $group" ;;
  esac
done
[ "$failures" -eq 0 ] && rm -rf "$WORK" && echo "cli_robustness: $groups: all passed"
exit $((failures > 0))
