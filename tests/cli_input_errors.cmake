# The command line on bad input (docs/cli.md "Exit codes"): each case's exit code, that stderr names
# where the problem is, and that nothing was written. Run by ctest with -DMAMBOSIM=... -DSOURCE=...
# -DWORK=... (a scratch directory, emptied first).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(failures "")

# expect(NAME RC STDERR_SUBSTRING ARGS...): run mambosim ARGS in WORK.
function(expect name rc needle)
  execute_process(COMMAND ${MAMBOSIM} ${ARGN} WORKING_DIRECTORY ${WORK} TIMEOUT 60
                  RESULT_VARIABLE got OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT "${got}" STREQUAL "${rc}")
    set(failures "${failures}\n${name}: exit ${got}, expected ${rc}; stderr: ${err}" PARENT_SCOPE)
    return()
  endif()
  string(FIND "${err}" "${needle}" at)
  if(at EQUAL -1)
    set(failures "${failures}\n${name}: stderr lacks '${needle}': ${err}" PARENT_SCOPE)
  endif()
  set(last_stdout "${out}" PARENT_SCOPE)
endfunction()

set(hover ${SOURCE}/scenarios/hover.yaml)
# --set attribution: the override as given, with its whole dotted key.
expect(set_spin 2 "--set vehicle.spin=[2,-1,1,-1]: vehicle.spin[0]:" validate ${hover} --set vehicle.spin=[2,-1,1,-1])
expect(set_list_item 2 "--set reference.center=[a,b,c]: reference.center[0]: expected a finite number, got 'a'"
       validate ${SOURCE}/scenarios/paper_lemniscate.yaml --set reference.center=[a,b,c])
expect(set_deep 2 "--set vehicle.nosuch.deep=1: vehicle.nosuch.deep: at vehicle.nosuch: unknown key"
       validate ${hover} --set vehicle.nosuch.deep=1)
expect(set_empty_value 2 "--set a.b=: a.b: expected a value" validate ${hover} --set a.b=)
expect(set_empty_part 2 "--set .duration=1: .duration: expected a dotted key" validate ${hover} --set .duration=1)
# --controller: unknown names list the available ones; an empty name is an error.
expect(controller_unknown 2 "available: indi, mellinger, pid, se3, tgelqr, tgelqr_integral" validate ${hover} --controller nosuch)
expect(controller_empty 2 "--controller" validate ${hover} --controller "")
# A controller that cannot be designed: bad input for validate, run and gains alike.
expect(lqr_validate 2 "--set controller.model.mass=1e300: controller.model.mass: the controller cannot be designed"
       validate ${hover} --controller tgelqr --set controller.model.mass=1e300)
expect(lqr_gains 2 "controller.lqr.max_error.x: expected a number in [1e-06, 1000000]"
       gains ${hover} --controller tgelqr --set controller.lqr.max_error.x=1e-300)
expect(lqr_run 2 "cannot be designed" run ${hover} --controller tgelqr --set controller.model.mass=1e300 --out lqr_run)
if(EXISTS ${WORK}/lqr_run)
  set(failures "${failures}\nlqr_run: wrote ${WORK}/lqr_run")
endif()
# Invalid UTF-8 in a name: refused at load with file, line and key; nothing written.
execute_process(COMMAND printf "name: caf\\377\\n" OUTPUT_FILE ${WORK}/utf8.yaml)
file(READ ${hover} hover_text)
string(REGEX REPLACE "(^|\n)name:[^\n]*" "" hover_text "${hover_text}")
string(REPLACE "../configs" "${SOURCE}/configs" hover_text "${hover_text}")
file(APPEND ${WORK}/utf8.yaml "${hover_text}")
expect(utf8_run 2 "utf8.yaml:1: name: invalid UTF-8 (byte 0xFF" run utf8.yaml --out utf8_out)
if(EXISTS ${WORK}/utf8_out)
  set(failures "${failures}\nutf8_run: wrote ${WORK}/utf8_out")
endif()
# Files that are not regular files.
execute_process(COMMAND mkfifo ${WORK}/fifo.yaml RESULT_VARIABLE mk)
if(mk EQUAL 0)
  expect(fifo 2 "a FIFO" run ${WORK}/fifo.yaml)
endif()
expect(directory 2 "expected a regular file, this is a directory" validate ${WORK})
# compare on a malformed metrics.json names the file and the key.
file(MAKE_DIRECTORY ${WORK}/bad_run ${WORK}/array_run)
file(MAKE_DIRECTORY ${WORK}/old_run)
file(WRITE ${WORK}/bad_run/metrics.json "{\"rmse_position_3d_m\": \"5\"}\n")
file(WRITE ${WORK}/array_run/metrics.json "[1, 2]\n")
# A metrics.json of the version before the metric renames: refused, naming the new name.
file(WRITE ${WORK}/old_run/metrics.json "{\"rmse_position_m\": {\"x\": 0.1, \"3d\": 0.2}}\n")
expect(compare_type 2 "bad_run/metrics.json: rmse_position_3d_m: expected a number or null, got string" compare bad_run)
expect(compare_renamed 2 "old_run/metrics.json: rmse_position_m: written before this version's metric renames (rmse_position_m.3d is now rmse_position_3d_m)" compare old_run)
expect(compare_array 2 "array_run/metrics.json: expected a JSON object, got array" compare array_run)
# Bad baselines are bad input (2), not regressions (1); nothing is updated.
file(WRITE ${WORK}/bl_key.yaml "scenario: ${hover}\ncontroller: pid\noverrides:\n  no.such: 1\nmetrics:\n  rmse_position_x_m: {abs_tol: 1}\n")
expect(baseline_key 2 "bl_key.yaml:4: overrides.no.such" regress ${WORK}/bl_key.yaml)
# A metric under its name before this version's renames: refused, naming the new name.
file(WRITE ${WORK}/bl_old.yaml "scenario: ${hover}\ncontroller: pid\nmetrics:\n  rmse_3d_m: {abs_tol: 1}\n")
expect(baseline_renamed 2 "bl_old.yaml:4: metrics.rmse_3d_m: metric rmse_3d_m was renamed rmse_position_3d_m in this version"
       regress ${WORK}/bl_old.yaml)
file(WRITE ${WORK}/bl_ctl.yaml "scenario: ${hover}\ncontroller: nosuch\nmetrics:\n  rmse_position_x_m: {abs_tol: 1}\n")
expect(baseline_controller 2 "bl_ctl.yaml:2: controller" regress ${WORK}/bl_ctl.yaml)
set(anchored "scenario: ${hover}\ncontroller: pid\noverrides: {duration: 0.1}\nmetrics:\n  rmse_position_x_m: &t {value: 1, abs_tol: 1}\n  rmse_position_y_m: *t\n")
file(WRITE ${WORK}/bl_anchor.yaml "${anchored}")
expect(baseline_anchor 2 "bl_anchor.yaml:5: YAML anchors and aliases" regress ${WORK}/bl_anchor.yaml --update)
file(READ ${WORK}/bl_anchor.yaml after)
if(NOT after STREQUAL anchored OR last_stdout MATCHES "updated")
  set(failures "${failures}\nbaseline_anchor: the file was changed or 'updated' printed")
endif()
file(WRITE ${WORK}/bl_docs.yaml "scenario: ${hover}\nmetrics:\n  rmse_position_x_m: {abs_tol: 1}\n---\nscenario: x\n")
expect(baseline_two_documents 2 "bl_docs.yaml:5: a second YAML document" regress ${WORK}/bl_docs.yaml)
# A ',' where a value should begin: yaml-cpp 0.7's LoadAll never returned on it (the fuzz finding
# kept in fuzz/regressions/scenario); every YAML reader refuses it at its line, at once.
set(comma_finding ${SOURCE}/fuzz/regressions/scenario/comma_at_line_start_yaml_cpp_loadall_never_returns.yaml)
expect(comma_scenario 2 "comma_at_line_start_yaml_cpp_loadall_never_returns.yaml:3: a ','" validate ${comma_finding})
file(WRITE ${WORK}/comma_sweep.yaml "# a sweep\n, grid: []\n")
expect(comma_sweep 2 "comma_sweep.yaml:2: a ','" sweep ${WORK}/comma_sweep.yaml --dry-run)
file(WRITE ${WORK}/comma_baseline.yaml "scenario: ${hover}\n...\n,\n")
expect(comma_baseline 2 "comma_baseline.yaml:3: a ','" regress ${WORK}/comma_baseline.yaml)
expect(comma_set 2 "--set duration=,: duration: a ','" validate ${hover} --set duration=,)
# A non-finite controller output ends the run controller_failed (exit 1) with valid outputs.
expect(nonfinite 1 "" run ${hover} --set sensor.attitude_noise=1e308 --set duration=1 --out nonfinite --quiet)
file(READ ${WORK}/nonfinite/metrics.json metrics)
string(JSON status GET "${metrics}" status)
file(READ ${WORK}/nonfinite/timeseries.csv series)
if(NOT status STREQUAL "controller_failed" OR series MATCHES "nan")
  set(failures "${failures}\nnonfinite: status ${status}, or NaN in timeseries.csv")
endif()

# A bad tune file: exit 2 naming file, line and key, nothing written (the default --out is tunes/<name>).
file(WRITE ${WORK}/tune_runs.yaml "scenario: ${hover}\ncontroller: tgelqr\nrandom:\n  samples: 2\n  seed: 1\n  parameters:\n    vehicle.mass: {scale: {normal: [1, 0.1]}}\n")
file(WRITE ${WORK}/tune_bad.yaml "sweep: tune_runs.yaml\nparameters:\n  controller.lqr.max_error.q: {min: 0.1, max: 10}\nobjective: {failure_value: 10}\noptimizer: {algorithm: sbplx, max_evaluations: 3}\nheld_out: {seed: 2}\n")
expect(tune_key 2 "tune_bad.yaml:3: parameters.controller.lqr.max_error.q: not a number" tune tune_bad.yaml)
file(WRITE ${WORK}/tune_seed.yaml "sweep: tune_runs.yaml\nparameters:\n  controller.lqr.max_error.z: {min: 0.1, max: 10}\nobjective: {failure_value: 10}\noptimizer: {algorithm: sbplx, max_evaluations: 3}\nheld_out: {seed: 1}\n")
expect(tune_seed 2 "tune_seed.yaml:6: held_out.seed: equals the sweep's random seed" tune tune_seed.yaml)
if(EXISTS ${WORK}/tunes)
  set(failures "${failures}\ntune: a bad tune file wrote ${WORK}/tunes")
endif()

if(failures)
  message(FATAL_ERROR "${failures}")
endif()
