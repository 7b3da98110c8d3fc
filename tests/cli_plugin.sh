#!/usr/bin/env bash
# `controller: {type: plugin, ...}` through every command of the CLI (docs/plugins.md): the
# geometric controller as a C plugin and as a C++ plugin, each named by a controller file that
# gives its library relative to itself, flies run, sweep, stats, compare, regress, tune and bench;
# the two write byte-identical time series and summaries; a baseline over the plugin fails when a
# gain is changed; every broken plugin is exit 2 naming file:line:key before anything is written;
# a step past --controller-timeout ends its run controller_failed.
#   tests/cli_plugin.sh MAMBOSIM SOURCE_DIR PLUGIN_DIR WORK_DIR
set -u
MAMBOSIM=$1 SRC=$2 PLUGINS=$3 WORK=$4
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK/ctl/build" && cd "$WORK" || exit 1

same_file() { cmp -s "$1" "$2" || fail "$1 and $2 differ"; }

# The plugins beside their controller files: library paths relative to the file naming them.
cp "$PLUGINS/libgeometric_c.so" "$PLUGINS/libgeometric_cpp.so" "$PLUGINS/libhostile_abi.so" \
  "$PLUGINS/libhostile_no_symbol.so" "$PLUGINS/libhostile_create.so" "$PLUGINS/libhostile_nan.so" \
  "$PLUGINS/libhostile_sleep.so" ctl/build/
for which in c cpp; do
  cat >"ctl/geometric_$which.yaml" <<EOF
type: plugin
library: build/libgeometric_$which.so
name: geometric_$which
params:
  position_omega: 2.0
  attitude_omega: 10.0
EOF
done

# ---- run: both plugins, two scenarios, byte-identical time series ----
for s in paper_lemniscate hardware_like_indoor; do
  for which in c cpp; do
    run_expect 0 "$s / geometric_$which: completed" \
      "$MAMBOSIM" run "$SRC/scenarios/$s.yaml" --controller ctl/geometric_$which.yaml --out "runs/$s-$which"
  done
  same_file "runs/$s-c/timeseries.csv" "runs/$s-cpp/timeseries.csv"
  grep -q "library: \"$WORK/ctl/build/libgeometric_c.so\"" "runs/$s-c/resolved.yaml" ||
    fail "resolved.yaml does not name the library by its absolute path"
  # resolved.yaml flies the same run again
  run_expect 0 "completed" "$MAMBOSIM" run "runs/$s-c/resolved.yaml" --out "runs/$s-again"
  same_file "runs/$s-c/timeseries.csv" "runs/$s-again/timeseries.csv"
done
# a --set of a declared parameter changes the flight; compare shows the two
run_expect 0 "completed" "$MAMBOSIM" run "$SRC/scenarios/paper_lemniscate.yaml" --controller ctl/geometric_c.yaml \
  --set controller.params.position_omega=1.0 --out runs/slow
cmp -s runs/slow/timeseries.csv runs/paper_lemniscate-c/timeseries.csv && fail "--set position_omega changed nothing"
run_expect 0 "position_omega" "$MAMBOSIM" compare runs/paper_lemniscate-c runs/slow

# ---- sweep over 20 seeds, both plugins; stats pairs them: every difference 0 ----
cat >twenty.yaml <<EOF
name: plugin_seeds
scenario: $SRC/scenarios/hardware_like_indoor.yaml
grid:
  controller: [ctl/geometric_c.yaml, ctl/geometric_cpp.yaml]
  zip:
    estimator.seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
    wind.dryden.seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
EOF
run_expect 0 "40 runs" "$MAMBOSIM" sweep twenty.yaml --out sweeps/twenty --jobs 2
c_rows=$(grep -c '^[0-9]*,ctl/geometric_c.yaml,' sweeps/twenty/summary.csv)
[ "$c_rows" = 20 ] || fail "expected 20 rows of the C plugin, got $c_rows"
diff <(grep ',ctl/geometric_c.yaml,' sweeps/twenty/summary.csv | cut -d, -f3-) \
  <(grep ',ctl/geometric_cpp.yaml,' sweeps/twenty/summary.csv | cut -d, -f3-) >/dev/null ||
  fail "the C and C++ plugins' sweep rows differ"
run_expect 0 "pairs 20 .both completed 20," \
  "$MAMBOSIM" stats sweeps/twenty --paired ctl/geometric_c.yaml ctl/geometric_cpp.yaml
run_expect 0 "A − B 0 ± 0  .0, 0." \
  "$MAMBOSIM" stats sweeps/twenty --paired ctl/geometric_c.yaml ctl/geometric_cpp.yaml
# a sweep over one of the plugin's parameters
cat >gains.yaml <<EOF
name: plugin_gains
scenario: $SRC/scenarios/step_x.yaml
controller: ctl/geometric_c.yaml
overrides: {duration: 3}
grid:
  controller.params.position_omega: [1.0, 2.0, 3.0]
EOF
run_expect 0 "3 completed" "$MAMBOSIM" sweep gains.yaml --out sweeps/gains --jobs 2
run_expect 0 "controller.params.position_omega" "$MAMBOSIM" stats sweeps/gains

# ---- regress: a baseline over the plugin passes, and fails when its gain is changed ----
# (a baseline's controller path is taken from the current directory, as --controller's)
mkdir -p baselines
cat >baselines/geometric_c.yaml <<EOF
scenario: $SRC/scenarios/step_x.yaml
controller: ctl/geometric_c.yaml
overrides: {duration: 3}
metrics:
  rmse_position_3d_m: {value: 0, rel_tol: 1.0e-3}
  max_position_error_m: {value: 0, rel_tol: 1.0e-3}
EOF
run_expect 1 "" "$MAMBOSIM" regress baselines
run_expect 0 "" "$MAMBOSIM" regress baselines --update
run_expect 0 "" "$MAMBOSIM" regress baselines
sed -i 's/position_omega: 2.0/position_omega: 2.5/' ctl/geometric_c.yaml
run_expect 1 "rmse_position_3d_m" "$MAMBOSIM" regress baselines
sed -i 's/position_omega: 2.5/position_omega: 2.0/' ctl/geometric_c.yaml
run_expect 0 "" "$MAMBOSIM" regress baselines

# ---- tune one of the plugin's parameters over a small sweep ----
cat >tune_sweep.yaml <<EOF
name: plugin_tune_sweep
scenario: $SRC/scenarios/step_x.yaml
controller: ctl/geometric_c.yaml
overrides: {duration: 3}
random:
  samples: 2
  seed: 1
  parameters:
    vehicle.mass: {scale: {normal: [1, 0.05]}}
EOF
cat >tune.yaml <<EOF
name: plugin_tune
sweep: tune_sweep.yaml
parameters:
  controller.params.position_omega: {min: 1.0, max: 4.0, initial: 1.2}
objective: {metric: rmse_position_3d_m, statistic: mean, failure_value: 10}
optimizer: {algorithm: neldermead, max_evaluations: 6}
held_out: {seed: 5, samples: 2}
EOF
run_expect 0 "" "$MAMBOSIM" tune tune.yaml --out tunes/plugin --jobs 2
[ -f tunes/plugin/best.yaml ] || fail "tune wrote no best.yaml"
grep -q "position_omega" tunes/plugin/best.yaml || fail "best.yaml has no position_omega"

# ---- bench ----
run_expect 0 "geometric_c" "$MAMBOSIM" bench "$SRC/scenarios/hover.yaml" --controller ctl/geometric_c.yaml -n 1 --warmup 0

# ---- broken plugins: exit 2 at file:line:key with the loader's message, nothing written ----
broken() {  # broken NAME LIBRARY CONTROLLER [EXTRA]: a controller file ctl/NAME.yaml
  printf 'type: plugin\nlibrary: %s\nname: %s\n%s' "$2" "$3" "${4:-}" >"ctl/$1.yaml"
}
broken missing build/libnothing.so x
broken no_symbol build/libhostile_no_symbol.so hostile
broken abi build/libhostile_abi.so hostile
broken unknown_param build/libgeometric_c.so geometric_c $'params:\n  position_omgea: 2\n'
broken out_of_range build/libgeometric_c.so geometric_c $'params:\n  position_omega: 1000\n'
broken create build/libhostile_create.so hostile $'params: {gain: 20}\n'
run_expect 2 "missing.yaml:2: controller.library: cannot open .*libnothing.so" \
  "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller ctl/missing.yaml --out out/missing
run_expect 2 "no_symbol.yaml:2: controller.library: .*undefined symbol: mambosim_plugin" \
  "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller ctl/no_symbol.yaml --out out/no_symbol
run_expect 2 "abi.yaml:2: controller.library: built for plugin ABI version 999" \
  "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller ctl/abi.yaml --out out/abi
run_expect 2 "unknown_param.yaml:5: controller.params.position_omgea: unknown key" \
  "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller ctl/unknown_param.yaml --out out/unknown
run_expect 2 "out_of_range.yaml:5: controller.params.position_omega: expected a number in" \
  "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller ctl/out_of_range.yaml --out out/range
run_expect 2 "create.yaml.*gain 20 is above 10" \
  "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller ctl/create.yaml --out out/create
# create()'s message with bytes that are not UTF-8 and an escape sequence reaches stderr as \xNN
broken create_bytes build/libhostile_create.so hostile $'params: {gain: 60}\n'
run_expect 2 'create_bytes.yaml.*gain \\xFF\\xFE \\x1B\[31mred' \
  "$MAMBOSIM" validate "$SRC/scenarios/hover.yaml" --controller ctl/create_bytes.yaml
"$MAMBOSIM" validate "$SRC/scenarios/hover.yaml" --controller ctl/create_bytes.yaml 2>&1 | LC_ALL=C grep -q $'\x1b' &&
  fail "create()'s escape sequence reached stderr raw"
# a library that is a directory or a FIFO: why it cannot be opened, at library:'s line; no hang
mkdir -p ctl/build/libdir.so && rm -f ctl/build/libfifo.so && mkfifo ctl/build/libfifo.so
broken dir build/libdir.so hostile
broken fifo build/libfifo.so hostile
run_expect 2 "dir.yaml:2: controller.library: cannot open .*: a directory, not a regular file" \
  timeout 20 "$MAMBOSIM" validate "$SRC/scenarios/hover.yaml" --controller ctl/dir.yaml
run_expect 2 "fifo.yaml:2: controller.library: cannot open .*: a FIFO \(named pipe\), not a regular file" \
  timeout 20 "$MAMBOSIM" validate "$SRC/scenarios/hover.yaml" --controller ctl/fifo.yaml
run_expect 2 "--set controller.params.position_omega=-1" \
  "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller ctl/geometric_c.yaml --set controller.params.position_omega=-1 \
  --out out/set
run_expect 2 "abi.yaml:2: controller.library" "$MAMBOSIM" validate "$SRC/scenarios/hover.yaml" --controller ctl/abi.yaml
# a sweep whose controller is broken flies nothing
cat >broken_sweep.yaml <<EOF
name: broken
scenario: $SRC/scenarios/hover.yaml
controller: ctl/abi.yaml
grid:
  duration: [1, 2]
EOF
run_expect 2 "broken_sweep.yaml:3: controller: .*abi.yaml:2: controller.library: built for plugin ABI version 999" \
  "$MAMBOSIM" sweep broken_sweep.yaml --out out/sweep
# and a baseline naming it, at its controller: line
mkdir -p broken_baselines
printf 'scenario: %s\ncontroller: ctl/abi.yaml\nmetrics:\n  rmse_position_3d_m: {value: 0, abs_tol: 1}\n' \
  "$SRC/scenarios/hover.yaml" >broken_baselines/abi.yaml
run_expect 2 "abi.yaml:2: controller: .*ctl/abi.yaml:2: controller.library" "$MAMBOSIM" regress broken_baselines
[ -e out ] && fail "a broken plugin left outputs: $(find out)"
# a broken one among a sweep's controllers is its runs' config_error, the other runs fly
cat >mixed_sweep.yaml <<EOF
name: mixed
scenario: $SRC/scenarios/hover.yaml
overrides: {duration: 1}
grid:
  controller: [ctl/geometric_c.yaml, ctl/abi.yaml]
EOF
run_expect 1 "1 completed, 1 config_error" "$MAMBOSIM" sweep mixed_sweep.yaml --out sweeps/mixed
grep -q '^1,ctl/abi.yaml,config_error,.*ABI version 999' sweeps/mixed/summary.csv ||
  fail "the broken plugin's run is not a config_error with the loader's message: $(cat sweeps/mixed/summary.csv)"
# a plugin whose step returns NaN ends its run controller_failed, the rest of the sweep intact
broken nan build/libhostile_nan.so hostile
cat >nan_sweep.yaml <<EOF
name: nan
scenario: $SRC/scenarios/step_x.yaml
overrides: {duration: 2}
grid:
  controller: [ctl/geometric_c.yaml, ctl/nan.yaml]
EOF
run_expect 1 "" "$MAMBOSIM" sweep nan_sweep.yaml --out sweeps/nan --jobs 2
grep -q '^0,ctl/geometric_c.yaml,completed,' sweeps/nan/summary.csv || fail "the good run of the NaN sweep did not complete"
grep -q '^1,ctl/nan.yaml,controller_failed,.*non-finite controller output' sweeps/nan/summary.csv ||
  fail "the NaN run is not controller_failed with its message: $(cat sweeps/nan/summary.csv)"

# --controller-timeout: a step of 0.3 s ends its run controller_failed; in a sweep the rest fly
broken sleep build/libhostile_sleep.so hostile
run_expect 1 "controller_failed .*over the timeout of 0.1 s" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" \
  --controller ctl/sleep.yaml --set duration=1 --controller-timeout 0.1 --out runs/sleep
grep -q '"status": "controller_failed"' runs/sleep/metrics.json || fail "the timed-out run's metrics.json: $(cat runs/sleep/metrics.json)"
run_expect 0 "completed" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller ctl/sleep.yaml --set duration=1 \
  --out runs/slept
run_expect 2 "controller-timeout" "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller-timeout -1
cat >sleep_sweep.yaml <<EOF
name: sleep
scenario: $SRC/scenarios/hover.yaml
overrides: {duration: 1}
grid:
  controller: [ctl/geometric_c.yaml, ctl/sleep.yaml]
EOF
run_expect 1 "1 completed, 1 controller_failed" "$MAMBOSIM" sweep sleep_sweep.yaml --out sweeps/sleep --controller-timeout 0.1
grep -q '^1,ctl/sleep.yaml,controller_failed,.*over the timeout of 0.1 s' sweeps/sleep/summary.csv ||
  fail "the sleeping plugin's row: $(cat sweeps/sleep/summary.csv)"

# ---- a flight code on the raw sensors (input MAMBOSIM_INPUT_SENSORS) ----
cp "$PLUGINS/libsensor_probe.so" "$PLUGINS/libhostile_abi1.so" ctl/build/
broken probe build/libsensor_probe.so sensor_probe $'params: {attitude_omega: 10.0}\n'
broken abi1 build/libhostile_abi1.so hostile
# without onboard sensors (step_x flies on the truth): exit 2 at the controller section, nothing written
run_expect 2 "probe.yaml:1: controller: plugin controller 'sensor_probe' reads the raw sensor readings.*estimator.type is truth" \
  "$MAMBOSIM" run "$SRC/scenarios/step_x.yaml" --controller ctl/probe.yaml --out out/probe
[ -e out/probe ] && fail "a refused flight code wrote out/probe"
run_expect 2 "probe.yaml:1: controller" "$MAMBOSIM" validate "$SRC/scenarios/hover.yaml" --controller ctl/probe.yaml
# a library of the first ABI (before the sensor suite): exit 2 at controller.library
run_expect 2 "abi1.yaml:2: controller.library: built for plugin ABI version 1, this mambosim loads version 2" \
  "$MAMBOSIM" run "$SRC/scenarios/hover.yaml" --controller ctl/abi1.yaml --out out/abi1
# with them: forwarding the built-in estimate it flies the estimate controller's run, byte for byte
run_expect 0 "completed" "$MAMBOSIM" run "$SRC/scenarios/hardware_like_indoor.yaml" --controller ctl/probe.yaml \
  --out runs/probe
same_file "runs/hardware_like_indoor-c/timeseries.csv" "runs/probe/timeseries.csv"
# and so behind a --controller-timeout (the bound wraps the controller; the readings still reach it)
run_expect 0 "completed" "$MAMBOSIM" run "$SRC/scenarios/hardware_like_indoor.yaml" --controller ctl/probe.yaml \
  --controller-timeout 10 --out runs/probe_timed
same_file "runs/hardware_like_indoor-c/timeseries.csv" "runs/probe_timed/timeseries.csv"

[ "$failures" -eq 0 ] && echo "cli_plugin: all passed"
exit $((failures > 0))
