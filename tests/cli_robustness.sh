#!/usr/bin/env bash
# The command line as a hostile user meets it, with real processes, signals and file-system
# failures: every exit code of the README table, relative paths, names that would escape their
# folder, two writers on one directory, interrupted runs and sweeps, stale temporaries, resume.
#   tests/cli_robustness.sh MAMBOSIM SOURCE_DIR WORK_DIR [GROUP...]
# Groups (default all): paths names sizes lock signals stale merge resume io codes lockfile streams
# baselines partial mixed journal jsonfiles
set -u
MAMBOSIM=$1 SRC=$2 WORK=$3
shift 3
groups=${*:-paths names sizes lock signals stale merge resume io codes lockfile streams baselines partial mixed journal jsonfiles}
rm -rf "$WORK" && mkdir -p "$WORK"
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"

# in_dir DIR CMD...: CMD run in DIR (run_expect runs its command in a subshell: the cd stays there).
in_dir() {
  cd "$1" || return 99
  shift
  "$@"
}

# A temporary of any process left in DIR (there must be none after a command ends).
no_temporaries() {
  local left
  left=$(find "$1" -name '*.mambosim-tmp.*' 2>/dev/null)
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
    # A name that cannot be a directory name fails validation, not the run part-way (exit 4 after
    # an empty runs/), and '.' would make the default output the parent folder itself.
    long=$(printf 'n%.0s' $(seq 300))
    run_expect 2 "name: is 300 bytes long, at most 100" "$MAMBOSIM" validate "$SRC/scenarios/hover.yaml" --set "name=$long"
    run_expect 2 "name: '\.' is the directory itself" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set 'name=.'
    [ -e "$WORK/names/runs" ] && fail "a rejected name made runs/: $(ls -A "$WORK/names/runs")"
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
    wait_for "$WORK/sig-run/timeseries.csv.mambosim-tmp.$pid"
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
    echo partial >"$WORK/stale/timeseries.csv.mambosim-tmp.999999999"
    echo partial >"$WORK/stale/metrics.json.mambosim-tmp.$$"
    echo "a user's file" >"$WORK/stale/thesis.tmp.999999999"  # not this program's, though no process 999999999 exists
    echo 999999999 >"$WORK/stale/.mambosim.lock"  # left by a kill -9: nobody holds its flock
    run_expect 0 "" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/stale" --quiet
    [ -e "$WORK/stale/timeseries.csv.mambosim-tmp.999999999" ] && fail "a dead process's temporary was not removed"
    [ -e "$WORK/stale/metrics.json.mambosim-tmp.$$" ] || fail "a live process's temporary was removed"
    [ -e "$WORK/stale/thesis.tmp.999999999" ] || fail "a user's file named like a temporary was removed"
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
    [ "$rc" -eq 4 ] && grep -q "timeseries.csv.mambosim-tmp.*File too large" <<<"$out" || fail "write beyond the limit: exit $rc, $out"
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
  lockfile)
    # The lock file is never followed through a link, nor opened when it is not a regular file.
    mkdir -p "$WORK/lk" && echo "precious" >"$WORK/victim"
    ln -s "$WORK/victim" "$WORK/lk/.mambosim.lock"
    run_expect 4 "lock file .*symbolic link" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/lk" --quiet
    [ "$(cat "$WORK/victim")" = "precious" ] || fail "the lock's symlink target was overwritten: $(cat "$WORK/victim")"
    [ -e "$WORK/lk/metrics.json" ] && fail "a run with a planted lock link wrote outputs"
    write_sweep "$WORK/lk.yaml" lk 2 1
    mkdir -p "$WORK/lks" && ln -s "$WORK/victim" "$WORK/lks/.mambosim.lock"
    run_expect 4 "lock file .*symbolic link" "$MAMBOSIM" sweep "$WORK/lk.yaml" --out "$WORK/lks" --quiet
    [ "$(cat "$WORK/victim")" = "precious" ] || fail "sweep --out: the lock's symlink target was overwritten"
    # A dangling link would have created a file outside DIR.
    mkdir -p "$WORK/lkd" && ln -s "$WORK/outside-file" "$WORK/lkd/.mambosim.lock"
    run_expect 4 "symbolic link" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/lkd" --quiet
    [ -e "$WORK/outside-file" ] && fail "a dangling lock link created $WORK/outside-file"
    # A FIFO as the lock: refused at once, not waited on.
    mkdir -p "$WORK/lkf" && mkfifo "$WORK/lkf/.mambosim.lock"
    run_expect 4 "not a regular file" timeout 20 "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/lkf" --quiet
    ;;
  streams)
    # stderr that cannot be written: the documented exit code all the same, never 134 (abort).
    for err in /dev/full closed; do
      for cmd in "validate $WORK/no-such.yaml:2" "run $SRC/scenarios/hover.yaml --set duration=abc:2" \
        "run $SRC/scenarios/hover.yaml --set duration=1 --out /sys/mambosim-test --quiet:4"; do
        want=${cmd##*:} args=${cmd%:*}
        # shellcheck disable=SC2086
        if [ "$err" = closed ]; then "$MAMBOSIM" $args >/dev/null 2>&-; else "$MAMBOSIM" $args >/dev/null 2>/dev/full; fi
        rc=$?
        [ "$rc" -eq "$want" ] || fail "stderr $err: '$args' exited $rc, expected $want"
      done
    done
    write_sweep "$WORK/st.yaml" st 2 1
    "$MAMBOSIM" sweep "$WORK/st.yaml" --out "$WORK/st-sweep" 2>/dev/full >/dev/null
    rc=$?
    [ "$rc" -eq 0 ] || fail "a sweep whose progress cannot be written exited $rc, expected 0"
    # stdout that cannot be written: the output is lost, so exit 4 (never 0), for every command.
    "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/st-run" --quiet
    mkdir -p "$WORK/st-base" && sed "s#^scenario: .*#scenario: $SRC/scenarios/hover.yaml#" \
      "$SRC/tests/baselines/pid_hover.yaml" >"$WORK/st-base/pid_hover.yaml"
    for args in "gains $SRC/scenarios/hover.yaml --controller tgelqr" "compare $WORK/st-run $WORK/st-run" \
      "regress $WORK/st-base" "bench $SRC/scenarios/hover.yaml --set duration=1 --repeats 1" \
      "validate $SRC/scenarios/hover.yaml" "run $SRC/scenarios/hover.yaml --set duration=1 --out $WORK/st-run2" \
      "merge $WORK/st-sweep --out $WORK/st-merged" "reference $SRC/scenarios/hover.yaml --set duration=1 --out $WORK/st-ref" \
      "stats $WORK/st-sweep" "sweep $WORK/st.yaml --dry-run" "--help"; do
      for out in /dev/full closed; do
        # shellcheck disable=SC2086
        if [ "$out" = closed ]; then msg=$("$MAMBOSIM" $args 2>&1 >&-); else msg=$("$MAMBOSIM" $args 2>&1 >/dev/full); fi
        rc=$?
        { [ "$rc" -eq 4 ] && grep -q "cannot write standard output" <<<"$msg"; } ||
          fail "stdout $out: '$args' exited $rc (expected 4, 'cannot write standard output'): $msg"
      done
    done
    # A closed stdout is never taken over by a file the command opens (the lock, an output).
    "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/st-closed" >&- 2>/dev/null
    "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/st-open" --quiet
    cmp -s "$WORK/st-closed/timeseries.csv" "$WORK/st-open/timeseries.csv" || fail "a closed stdout's summary went into a file"
    ;;
  baselines)
    # regress refuses what cannot be a case instead of skipping it.
    for kind in dangling fifo dir loop; do
      d="$WORK/bl-$kind" && mkdir -p "$d"
      sed "s#^scenario: .*#scenario: $SRC/scenarios/hover.yaml#" "$SRC/tests/baselines/pid_hover.yaml" >"$d/ok.yaml"
      case $kind in
      dangling) ln -s "$WORK/no-such-case.yaml" "$d/bad.yaml" ;;
      fifo) mkfifo "$d/bad.yaml" ;;
      dir) mkdir "$d/bad.yaml" ;;
      loop) ln -s "$d/bad.yaml" "$d/bad.yaml" ;;
      esac
      run_expect 2 "bad.yaml: (cannot open file|expected a regular file)" timeout 60 "$MAMBOSIM" regress "$d"
    done
    # A symbolic link loop given as the baseline: a file-named input error (2), not a raw
    # filesystem error (4).
    ln -s "$WORK/bl-self.yaml" "$WORK/bl-self.yaml"
    run_expect 2 "bl-self.yaml: cannot open file: Too many levels of symbolic links" "$MAMBOSIM" regress "$WORK/bl-self.yaml"
    # --update keeps a symlinked baseline a link (its target updated) and keeps the file's mode.
    mkdir -p "$WORK/bl-up/store"
    sed -e "s#^scenario: .*#scenario: $SRC/scenarios/hover.yaml#" -e 's#value: 0.6180300000000138#value: 0.5#' \
      "$SRC/tests/baselines/pid_hover.yaml" >"$WORK/bl-up/store/target.yaml"
    ln -s store/target.yaml "$WORK/bl-up/case.yaml"
    chmod 600 "$WORK/bl-up/store/target.yaml"
    run_expect 0 "updated" "$MAMBOSIM" regress "$WORK/bl-up/case.yaml" --update
    [ -L "$WORK/bl-up/case.yaml" ] || fail "regress --update replaced a symlinked baseline by a file"
    grep -q "value: 0.6180300000000138" "$WORK/bl-up/store/target.yaml" || fail "regress --update did not update the link's target"
    [ "$(stat -c %a "$WORK/bl-up/store/target.yaml")" = 600 ] ||
      fail "regress --update changed mode 600 to $(stat -c %a "$WORK/bl-up/store/target.yaml")"
    sed -i 's#value: 0.6180300000000138#value: 0.5#' "$WORK/bl-up/store/target.yaml" && chmod 444 "$WORK/bl-up/store/target.yaml"
    run_expect 0 "updated" "$MAMBOSIM" regress "$WORK/bl-up/store/target.yaml" --update
    [ "$(stat -c %a "$WORK/bl-up/store/target.yaml")" = 444 ] ||
      fail "regress --update changed mode 444 to $(stat -c %a "$WORK/bl-up/store/target.yaml")"
    ;;
  partial)
    # A disk that fills part-way through a run's output set leaves no set (or a complete one),
    # never timeseries.csv and resolved.yaml without metrics.json. A tmpfs of N pages, as root,
    # for N from too small for anything to enough for everything.
    mnt="$WORK/small-fs" && mkdir -p "$mnt"
    if ! mount -t tmpfs -o size=4k tmpfs "$mnt" 2>/dev/null; then
      echo "partial: cannot mount a tmpfs here (not root?): skipped"
    else
      "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=2 --out "$WORK/pf-ref" --quiet
      pages=$(($(du -B4096 --apparent-size -c "$WORK"/pf-ref/* | tail -1 | cut -f1) + 4))
      saw4=0
      for ((n = 1; n <= pages; ++n)); do
        mount -o remount,size=$((n * 4))k "$mnt"
        rm -rf "${mnt:?}"/*
        "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=2 --out "$mnt/out" --quiet 2>/dev/null
        rc=$?
        have=$(cd "$mnt/out" 2>/dev/null && ls -A | tr '\n' ' ')
        if [ "$rc" -eq 0 ]; then
          [ "$have" = "metrics.json resolved.yaml timeseries.csv " ] || fail "tmpfs of $n pages: exit 0 with '$have'"
        else
          saw4=$((saw4 + (rc == 4)))
          { [ "$rc" -eq 4 ] && [ -z "$have" ]; } || fail "tmpfs of $n pages: exit $rc left '$have'"
        fi
      done
      umount "$mnt"
      [ "$saw4" -gt 0 ] || fail "no tmpfs size made the run fail"
    fi
    ;;
  mixed)
    # One kind of output per directory: a run, a sweep and a tune never share one.
    write_sweep "$WORK/mx.yaml" mx 2 1
    "$MAMBOSIM" sweep "$WORK/mx.yaml" --out "$WORK/mx-sweep" --quiet
    cp "$WORK/mx-sweep/summary.csv" "$WORK/mx-summary.csv"
    run_expect 2 "mx-sweep: holds a sweep's results \(sweep.json\)" \
      "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/mx-sweep" --quiet
    [ -e "$WORK/mx-sweep/metrics.json" ] && fail "a run wrote into a sweep's directory"
    printf '%s\n' "name: mxr" "scenario: $SRC/scenarios/hover.yaml" "controller: pid" \
      "overrides: {duration: 1, output.decimation: 50}" "random: {samples: 1, seed: 1, parameters: {vehicle.mass: {scale: {normal: [1, 0.01]}}}}" \
      >"$WORK/mxr.yaml"
    printf '%s\n' "sweep: mxr.yaml" "parameters:" "  controller.gains.xy.p: {min: 0.1, max: 1}" \
      "objective: {failure_value: 10}" "optimizer: {algorithm: sbplx, max_evaluations: 2}" \
      "held_out: {seed: 99, samples: 1}" >"$WORK/mx-tune.yaml"
    run_expect 2 "holds a sweep's results" "$MAMBOSIM" tune "$WORK/mx-tune.yaml" --out "$WORK/mx-sweep" --quiet
    mkdir -p "$WORK/mx-tunedir" && echo '{}' >"$WORK/mx-tunedir/tune.json"
    run_expect 2 "holds a tune's results \(tune.json\)" "$MAMBOSIM" sweep "$WORK/mx.yaml" --out "$WORK/mx-tunedir" --quiet
    "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/mx-run" --quiet
    run_expect 2 "holds a run's outputs" "$MAMBOSIM" sweep "$WORK/mx.yaml" --out "$WORK/mx-run" --quiet
    run_expect 2 "holds a run's outputs" "$MAMBOSIM" merge "$WORK/mx-sweep" --out "$WORK/mx-run"
    cmp -s "$WORK/mx-sweep/summary.csv" "$WORK/mx-summary.csv" || fail "a refused command changed the sweep"
    ;;
  journal)
    # Tampered journal values are not results: reported, and the run flown again.
    write_sweep "$WORK/jr.yaml" jr 4 1
    "$MAMBOSIM" sweep "$WORK/jr.yaml" --out "$WORK/jr" --quiet
    cp "$WORK/jr/summary.csv" "$WORK/jr-summary.csv"
    for edit in 's/^1,2,completed,/1,2,bogus,/' 's/^2,3,completed,[^,]*,/2,3,completed,abc,/' \
      's/^2,3,completed,[^,]*,/2,3,completed,nan,/' 's/^3,4,completed,[^,]*,/3,4,completed,,/'; do
      sed -i "$edit" "$WORK/jr/journal.csv"
      run_expect 0 "is not one this program wrote" "$MAMBOSIM" sweep "$WORK/jr.yaml" --out "$WORK/jr" --resume
      cmp -s "$WORK/jr/summary.csv" "$WORK/jr-summary.csv" || fail "journal edit '$edit' reached summary.csv"
    done
    # Two rows for one run: neither is trusted.
    line=$(grep '^1,' "$WORK/jr/journal.csv")
    echo "${line/completed/diverged}" >>"$WORK/jr/journal.csv"
    run_expect 0 "row of run 1 .*more than one row" "$MAMBOSIM" sweep "$WORK/jr.yaml" --out "$WORK/jr" --resume
    cmp -s "$WORK/jr/summary.csv" "$WORK/jr-summary.csv" || fail "a duplicated journal row reached summary.csv"
    # --resume refuses a changed sweep: an added grid value, a changed name.
    sed 's/sensor.seed: \[1, 2, 3, 4\]/sensor.seed: [1, 2, 3, 4, 5]/' "$WORK/jr.yaml" >"$WORK/jr-more.yaml"
    run_expect 2 "holds a different sweep" "$MAMBOSIM" sweep "$WORK/jr-more.yaml" --out "$WORK/jr" --resume --quiet
    sed 's/^name: jr/name: jr2/' "$WORK/jr.yaml" >"$WORK/jr-name.yaml"
    run_expect 2 "holds the sweep named 'jr', not 'jr2'" "$MAMBOSIM" sweep "$WORK/jr-name.yaml" --out "$WORK/jr" --resume --quiet
    cmp -s "$WORK/jr/summary.csv" "$WORK/jr-summary.csv" || fail "a refused --resume changed summary.csv"
    # merge refuses shards whose sweep.json disagree although their fingerprints agree.
    for k in 1 2; do "$MAMBOSIM" sweep "$WORK/jr.yaml" --shard $k/2 --out "$WORK/jr-$k" --quiet; done
    sed -i 's/"total_runs": 4/"total_runs": 5/' "$WORK/jr-2/sweep.json"
    run_expect 2 "total_runs: 5 runs" "$MAMBOSIM" merge "$WORK/jr-1" "$WORK/jr-2" --out "$WORK/jr-merged"
    run_expect 2 "total_runs: 5 runs" "$MAMBOSIM" merge "$WORK/jr-2" "$WORK/jr-1" --out "$WORK/jr-merged2"
    ;;
  jsonfiles)
    # sweep.json and tune.json of the wrong shape: errors naming the file (exit 2), no raw library text.
    write_sweep "$WORK/js.yaml" js 2 1
    for content in null '[]' 1; do
      "$MAMBOSIM" sweep "$WORK/js.yaml" --out "$WORK/js" --quiet
      echo "$content" >"$WORK/js/sweep.json"
      run_expect 2 "js/sweep.json: (format: expected|expected a JSON object)" "$MAMBOSIM" stats "$WORK/js"
      run_expect 2 "js/sweep.json: (format: expected|expected a JSON object)" \
        "$MAMBOSIM" sweep "$WORK/js.yaml" --out "$WORK/js" --resume --quiet
      run_expect 2 "js/sweep.json: (format: expected|expected a JSON object)" "$MAMBOSIM" merge "$WORK/js" --out "$WORK/js-m"
      rm -rf "${WORK:?}/js" "${WORK:?}/js-m"
    done
    # Fields of the wrong type in a real sweep.json: the file and the key, not the JSON library's
    # type_error (stats printed "[json.exception.type_error.302] type must be string").
    "$MAMBOSIM" sweep "$WORK/js.yaml" --out "$WORK/js" --quiet
    cp "$WORK/js/sweep.json" "$WORK/js-sweep.json"
    sed -i 's/"name": "js"/"name": 1/' "$WORK/js/sweep.json"
    run_expect 2 "js/sweep.json: name: expected a string, got number" "$MAMBOSIM" stats "$WORK/js"
    run_expect 2 "js/sweep.json: name: expected a string" "$MAMBOSIM" sweep "$WORK/js.yaml" --out "$WORK/js" --resume --quiet
    run_expect 2 "js/sweep.json: name: expected a string" "$MAMBOSIM" merge "$WORK/js" --out "$WORK/js-m"
    sed 's/"grid_parameters": \[/"grid_parameters": [1, /' "$WORK/js-sweep.json" >"$WORK/js/sweep.json"
    run_expect 2 "js/sweep.json: grid_parameters: expected a list of strings, got array" "$MAMBOSIM" stats "$WORK/js"
    rm -rf "${WORK:?}/js" "${WORK:?}/js-m"
    # metrics.json fields of the wrong type in view: the file and the key.
    "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --set duration=1 --out "$WORK/jv" >/dev/null
    sed -i 's/"scenario": "[^"]*"/"scenario": 1/' "$WORK/jv/metrics.json"
    run_expect 2 "jv/metrics.json: scenario: expected a string, got number" "$MAMBOSIM" view "$WORK/jv" --out "$WORK/jv.html"
    # A symbolic link loop as journal.csv: the file and its reason, exit 2.
    "$MAMBOSIM" sweep "$WORK/js.yaml" --out "$WORK/js" --quiet
    rm "$WORK/js/journal.csv" && ln -s journal.csv "$WORK/js/journal.csv"
    run_expect 2 "journal.csv: cannot open file: Too many levels of symbolic links" \
      "$MAMBOSIM" sweep "$WORK/js.yaml" --out "$WORK/js" --resume --quiet
    printf '%s\n' "name: jsr" "scenario: $SRC/scenarios/hover.yaml" "controller: pid" \
      "overrides: {duration: 1, output.decimation: 50}" "random: {samples: 1, seed: 1, parameters: {vehicle.mass: {scale: {normal: [1, 0.01]}}}}" \
      >"$WORK/jsr.yaml"
    printf '%s\n' "sweep: jsr.yaml" "parameters:" "  controller.gains.xy.p: {min: 0.1, max: 1}" \
      "objective: {failure_value: 10}" "optimizer: {algorithm: sbplx, max_evaluations: 2}" \
      "held_out: {seed: 99, samples: 1}" >"$WORK/js-tune.yaml"
    mkdir -p "$WORK/js-tune" && echo null >"$WORK/js-tune/tune.json"
    run_expect 2 "js-tune/tune.json: expected a JSON object" "$MAMBOSIM" tune "$WORK/js-tune.yaml" --out "$WORK/js-tune" --resume --quiet
    echo '{"fingerprint": 1}' >"$WORK/js-tune/tune.json"
    run_expect 2 "js-tune/tune.json: fingerprint: expected a string, got number" \
      "$MAMBOSIM" tune "$WORK/js-tune.yaml" --out "$WORK/js-tune" --resume --quiet
    ;;
  *) fail "unknown group $group" ;;
  esac
done
[ "$failures" -eq 0 ] && rm -rf "$WORK" && echo "cli_robustness: $groups: all passed"
exit $((failures > 0))
