#!/usr/bin/env bash
# The sharded sweep scripts against real engines: scripts/slurm/sweep.sbatch on a real single-node
# Slurm (scripts/slurm/local-cluster) and scripts/parallel-sweep on GNU parallel, each checked
# against an unsharded run of the same sweep.
#
#   sweep_cluster_test.sh reference WORK   # the unsharded run: WORK/reference/summary.csv
#   sweep_cluster_test.sh slurm WORK       # job array + merge, a cancelled task, the re-submission
#   sweep_cluster_test.sh parallel WORK    # parallel-sweep, an interrupted run, the re-run
#
# Environment: MAMBOSIM (the binary), SOURCE (the repository). Exit 0 passed, 1 failed, 77 skipped
# (no root or no Slurm/munge/parallel on a developer machine; under CI=true that is a failure).
set -euo pipefail
mode=${1:?mode}
work=$(realpath -m "${2:?work directory}")
source_dir=${SOURCE:?SOURCE: the repository}
bin=${MAMBOSIM:?MAMBOSIM: the mambosim binary}
sweep_file="$source_dir/scenarios/sweeps/pid_mass_wind.yaml"
reference="$work/reference/summary.csv"
shards=4
runs=32  # pid_mass_wind: 2 masses x 2 winds x 8 samples
# Every wait in here ends by one deadline well inside ctest's TIMEOUT (300 s), so the EXIT trap,
# which stops the cluster, always runs. A run takes ~0.06 s of CPU, a whole sweep ~2 s; the rest
# is Slurm's start-up and scheduling, ~1 s a job.
deadline=$((SECONDS + 240))
trap 'exit 130' INT
trap 'exit 143' TERM

fail() { echo "FAIL: $*" >&2; exit 1; }
note() { echo "--- $*"; }
skip_or_fail() {
  if [[ "${CI:-}" == true ]]; then fail "$1 (CI=true: this test must run)"; fi
  echo "SKIP: $1" >&2
  exit 77
}

# Complete journal rows (run_id first), header and any line a kill cut short left out.
journal_rows() {  # SHARD_DIR
  [[ -f "$1/journal.csv" ]] || return 0
  awk 'NR > 1' "$1/journal.csv" | { grep -E '^[0-9]+,' || true; } | LC_ALL=C sort
}
row_count() { journal_rows "$1" | wc -l; }
row_ids() { journal_rows "$1" | cut -d, -f1 | sort -n | tr '\n' ' ' | sed 's/ $//'; }
# The run ids of shard K of N that are not in IDS.
missing_ids() {  # K N IDS
  local id
  for ((id = $1 - 1; id < runs; id += $2)); do
    [[ " $3 " == *" $id "* ]] || printf '%s ' "$id"
  done | sed 's/ $//'
}

# Checks that the re-run kept every row in BEFORE verbatim (wall_time_s included: a run flown again
# would have a new one) and added rows for exactly the ids in MISSING.
check_only_missing_flown() {  # SHARD_DIR BEFORE_FILE MISSING
  local after added
  after=$(journal_rows "$1")
  [[ -z "$(LC_ALL=C comm -23 "$2" <(echo "$after"))" ]] ||
    fail "$1: rows of the first attempt were changed or dropped by the re-run"
  added=$(LC_ALL=C comm -13 "$2" <(echo "$after") | cut -d, -f1 | sort -n | tr '\n' ' ' | sed 's/ $//')
  [[ "$added" == "$3" ]] || fail "$1: the re-run flew runs [$added], expected exactly the missing [$3]"
}

check_identical() {  # SUMMARY
  cmp "$reference" "$1" || fail "$1 differs from the unsharded run's $reference"
  note "$1 is byte-identical to the unsharded run ($(($(wc -l <"$1") - 1)) runs)"
}

run_reference() {
  rm -rf "$work/reference"
  mkdir -p "$work"
  "$bin" sweep "$sweep_file" --out "$work/reference" --jobs 2 --quiet
  [[ $(($(wc -l <"$reference") - 1)) -eq $runs ]] || fail "the reference sweep has not $runs rows"
}

# ---------------------------------------------------------------------------------------------
# Slurm

cluster="$work/cluster"
local_cluster="$source_dir/scripts/slurm/local-cluster"

# State of one job or array task (JOB or JOB_TASK) as the controller sees it; empty once forgotten.
job_field() {  # JOB FIELD
  { scontrol -o show job "$1" 2>/dev/null || true; } | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1
}
job_state() { job_field "$1" JobState; }

wait_jobs_done() {  # JOB...
  local j
  for j in "$@"; do
    while squeue -h -j "$j" 2>/dev/null | grep -q .; do
      ((SECONDS < deadline)) || { squeue >&2; fail "job $j still queued or running at the test's deadline"; }
      sleep 0.5
    done
  done
}

# Submits the sweep through the unchanged sbatch file; sets array_job and merge_job.
submit() {  # LABEL
  local out
  note "submission ($1): scripts/slurm/sweep.sbatch $sweep_file $work/slurm $shards"
  out=$(cd "$work/logs" && SBATCH_ARGS="$sbatch_args" MAMBOSIM="$bin" \
    "$source_dir/scripts/slurm/sweep.sbatch" "$sweep_file" "$work/slurm" "$shards")
  echo "$out"
  array_job=$(sed -n 's/^submitted array job \([0-9]*\) .*/\1/p' <<<"$out")
  merge_job=$(sed -n 's/.* and merge job \([0-9]*\)$/\1/p' <<<"$out")
  [[ -n "$array_job" && -n "$merge_job" ]] || fail "could not read the job ids from sweep.sbatch's output"
}

# One line per job or array task, the fields that tell what happened.
show_jobs() {  # JOB...
  local j
  for j in "$@"; do
    scontrol -o show job "$j" | awk '{
      line = ""
      for (i = 1; i <= NF; i++)
        if ($i ~ /^(JobId|ArrayJobId|ArrayTaskId|JobName|JobState|Reason|Dependency|ExitCode|NumCPUs|RunTime)=/)
          line = line "  " $i
      print line
    }' | LC_ALL=C sort -t= -k2,2n
  done
}

# Checks that every task of the array ended COMPLETED except, if given, task EXCEPT.
check_tasks_completed() {  # EXCEPT
  local i state
  for ((i = 0; i < shards; i++)); do
    [[ "$i" == "${1:-}" ]] && continue
    state=$(job_state "${array_job}_$i")
    [[ "$state" == COMPLETED ]] || fail "array task ${array_job}_$i ended $state"
  done
}

show_logs() {  # JOB...
  local j f
  for j in "$@"; do
    for f in "$work/logs"/*-"$j"{,_*}.log; do
      [[ -f "$f" ]] || continue
      echo "  == ${f##*/}"
      # Progress lines aside (every 5 s in a log), each task's and merge's own report.
      grep -v '^sweep: [0-9]*/' "$f" | sed 's/^/  /'
    done
  done
}

# The pid of shard K's sweep process, found by its unique --out argument in /proc: cheaper than
# asking Slurm (scontrol listpids), which on a busy machine can take longer than a task's runs.
# Wait for the submitted array and its merge to end, then show their states and logs.
await_submission() {
  wait_jobs_done "$array_job" "$merge_job"
  note "task and merge states"
  show_jobs "$array_job" "$merge_job"
  note "job logs"
  show_logs "$array_job" "$merge_job"
}

shard_pid() {  # K
  pgrep -f -- "--out $work/slurm/shard-$1 --resume" || true
}

# Cancels one array task with scancel after it has finished some but not all of its 8 runs, and
# sets cancelled_task (the array index) and cancelled_k (its shard); returns 1 if every task
# finished before one could be caught. The task is frozen (SIGSTOP) as soon as it is seen running,
# then let fly in short slices (SIGCONT, 50 ms, SIGSTOP) until its journal has a row: on a busy
# machine this test's polling may lag far behind the task, and a task flies its 8 runs in half a
# second.
cancel_one_task_midway() {
  local i k pids rows per_shard=$((runs / shards))
  while ((SECONDS < deadline)); do
    for ((i = 0; i < shards; i++)); do
      k=$((i + 1))
      pids=$(shard_pid "$k")
      [[ -n "$pids" ]] || continue
      # shellcheck disable=SC2086  # a list of pids: the task's own processes
      kill -STOP $pids 2>/dev/null || continue
      while :; do
        rows=$(row_count "$work/slurm/shard-$k")
        # Caught too late (SIGTERM lets the sweep finish the run in flight, which could be its
        # last): let it end, try another task.
        if ((rows >= per_shard - 1)); then
          # shellcheck disable=SC2086
          kill -CONT $pids 2>/dev/null || true
          break
        fi
        if ((rows >= 1)); then
          note "cancelling array task ${array_job}_$i (shard $k/$shards) with $rows of $per_shard runs done"
          scancel "${array_job}_$i"
          cancelled_task=$i
          cancelled_k=$k
          return 0
        fi
        # shellcheck disable=SC2086
        kill -CONT $pids 2>/dev/null || break  # it ended
        sleep 0.05
        # shellcheck disable=SC2086
        kill -STOP $pids 2>/dev/null || break
      done
    done
    # Nothing left to catch once no task is running or pending.
    squeue -h -j "$array_job" 2>/dev/null | grep -q . || return 1
    sleep 0.02
  done
  fail "no array task could be caught mid-way by the test's deadline"
}

run_slurm() {
  [[ "$(id -u)" -eq 0 ]] || skip_or_fail "the Slurm test needs root (slurmd starts jobs as their owner)"
  local c
  for c in munged slurmctld slurmd sbatch; do
    command -v "$c" >/dev/null || skip_or_fail "$c is not installed (scripts/setup-deps --cluster)"
  done
  rm -rf "$work/slurm" "$work/logs"
  mkdir -p "$work/logs"
  # A cluster left behind by an earlier, killed run of this test is stopped first.
  "$local_cluster" stop "$cluster" 2>/dev/null || true
  rm -rf "$cluster"
  trap '"$local_cluster" stop "$cluster" || true' EXIT
  "$local_cluster" start "$cluster"
  export SLURM_CONF="$cluster/slurm.conf"
  # What a site sets (partition, time limit; also --account, --mem-per-cpu): here the local
  # partition, and one CPU per task, since the sbatch file's 4 would not fit a small CI node.
  sbatch_args="--partition=local --cpus-per-task=1 --time=00:10:00"

  # 1. The array and its merge, undisturbed.
  submit "first"
  await_submission
  check_tasks_completed
  [[ "$(job_state "$merge_job")" == COMPLETED ]] || fail "merge job $merge_job ended $(job_state "$merge_job")"
  check_identical "$work/slurm/merged/summary.csv"

  # 2. A fresh sweep where one array task is cancelled mid-way.
  local attempt
  for attempt in 1 2 3; do
    rm -rf "$work/slurm"
    submit "to be interrupted"
    cancel_one_task_midway && break
    note "every task of array job $array_job ended before one was caught; submitting afresh"
    wait_jobs_done "$array_job" "$merge_job"
    ((attempt < 3)) || fail "no array task was caught with some but not all of its runs done, in 3 arrays"
  done
  await_submission
  local state k ids missing
  state=$(job_state "${array_job}_$cancelled_task")
  [[ "$state" == CANCELLED ]] || fail "array task ${array_job}_$cancelled_task ended $state, not CANCELLED"
  check_tasks_completed "$cancelled_task"
  [[ "$(job_state "$merge_job")" == FAILED ]] ||
    fail "merge job $merge_job ended $(job_state "$merge_job"), expected FAILED (exit 1: runs missing)"
  mkdir -p "$work/before"
  for ((k = 1; k <= shards; k++)); do journal_rows "$work/slurm/shard-$k" >"$work/before/shard-$k"; done
  ids=$(row_ids "$work/slurm/shard-$cancelled_k")
  missing=$(missing_ids "$cancelled_k" "$shards" "$ids")
  [[ -n "$missing" ]] || fail "the cancelled task had flown all its runs"
  note "shard $cancelled_k kept runs [$ids]; missing [$missing]"
  # merge's report: "N runs missing: a, b, c".
  grep -qxF "mambosim merge: $(wc -w <<<"$missing") runs missing: ${missing// /, }" \
    "$work/logs/mambosim-merge-$merge_job.log" ||
    fail "the merge log does not list exactly the missing runs [$missing]"

  # 3. The same command again: only the missing runs fly, the result is the unsharded one.
  submit "re-submission, same arguments"
  await_submission
  check_tasks_completed
  [[ "$(job_state "$merge_job")" == COMPLETED ]] || fail "merge job $merge_job ended $(job_state "$merge_job")"
  local expect flown log
  for ((k = 1; k <= shards; k++)); do
    expect=""
    ((k == cancelled_k)) && expect=$missing
    check_only_missing_flown "$work/slurm/shard-$k" "$work/before/shard-$k" "$expect"
    # The task's own report agrees: "... (shard K/4: 8 runs), F run now, D already done; ...".
    flown=$(wc -w <<<"$expect")
    log="$work/logs/mambosim-sweep-${array_job}_$((k - 1)).log"
    grep -qF "(shard $k/$shards: $((runs / shards)) runs), $flown run now, $((runs / shards - flown)) already done;" \
      "$log" || fail "$log does not report $flown runs flown"
  done
  note "the re-submission flew exactly runs [$missing]; every other row is the first attempt's"
  check_identical "$work/slurm/merged/summary.csv"
  note "finished jobs as Slurm logged them ($cluster/jobcomp.log)"
  sed 's/^/  /' "$cluster/jobcomp.log"
}

# ---------------------------------------------------------------------------------------------
# GNU parallel

run_parallel() {
  command -v parallel >/dev/null || skip_or_fail "GNU parallel is not installed (scripts/setup-deps --cluster)"
  local out="$work/parallel" k pid rc=0 missing ids
  rm -rf "$out"
  MAMBOSIM="$bin" "$source_dir/scripts/parallel-sweep" "$sweep_file" "$out" "$shards" -- -j 2
  check_identical "$out/merged/summary.csv"

  # Interrupted: the whole run is ended (SIGTERM to its process group, as a Ctrl-C or a lost
  # session would) once some shards have results; the same command again completes it. As with
  # Slurm, the run flies in 50 ms slices (SIGCONT ... SIGSTOP of its process group) until it has
  # rows, so a lagging test cannot miss the moment.
  rm -rf "$out"
  setsid env MAMBOSIM="$bin" "$source_dir/scripts/parallel-sweep" "$sweep_file" "$out" "$shards" -- -j 2 \
    >"$work/parallel-interrupted.log" 2>&1 &
  pid=$!  # setsid did not fork (a background job leads no group): pid is the new process group
  until kill -0 -- "-$pid" 2>/dev/null; do  # once setsid has run
    kill -0 "$pid" 2>/dev/null || fail "parallel-sweep did not start"
    sleep 0.01
  done
  while kill -STOP -- "-$pid" 2>/dev/null; do
    (($(cat "$out"/shard-*/journal.csv 2>/dev/null | grep -cE '^[0-9]+,' || true) >= 2)) && break
    ((SECONDS < deadline)) || { kill -KILL -- "-$pid" 2>/dev/null; fail "parallel-sweep produced no rows"; }
    kill -CONT -- "-$pid"
    sleep 0.05
  done
  kill -TERM -- "-$pid" 2>/dev/null || fail "parallel-sweep ended before it could be interrupted"
  kill -CONT -- "-$pid" 2>/dev/null || true
  wait "$pid" || rc=$?
  # The shards (same process group) are gone before anything reads or resumes their directories.
  while kill -0 -- "-$pid" 2>/dev/null; do
    ((SECONDS < deadline)) || fail "shards of the interrupted parallel-sweep still running"
    sleep 0.05
  done
  note "interrupted parallel-sweep (exit $rc)"
  mkdir -p "$work/parallel-before"
  missing=""
  for ((k = 1; k <= shards; k++)); do
    journal_rows "$out/shard-$k" >"$work/parallel-before/shard-$k"
    ids=$(row_ids "$out/shard-$k")
    missing+=" $(missing_ids "$k" "$shards" "$ids")"
  done
  [[ -n "${missing// /}" ]] || fail "the interrupted run had flown every run"
  note "missing after the interruption: [$(xargs -n 1 <<<"$missing" | sort -n | xargs)]"
  MAMBOSIM="$bin" "$source_dir/scripts/parallel-sweep" "$sweep_file" "$out" "$shards" -- -j 2
  for ((k = 1; k <= shards; k++)); do
    ids=$(cut -d, -f1 "$work/parallel-before/shard-$k" | sort -n | tr '\n' ' ')
    check_only_missing_flown "$out/shard-$k" "$work/parallel-before/shard-$k" "$(missing_ids "$k" "$shards" "$ids")"
  done
  note "the re-run flew exactly the missing runs"
  check_identical "$out/merged/summary.csv"
}

case "$mode" in
  reference) run_reference ;;
  slurm) run_slurm ;;
  parallel) run_parallel ;;
  *) fail "unknown mode $mode" ;;
esac
