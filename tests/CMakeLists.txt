find_package(GTest REQUIRED)
include(GoogleTest)

mambosim_add_test(test_so3 SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/math/test/test_so3.cpp DEPS mambosim::math LABELS unit)
mambosim_add_test(test_model SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/model/test/test_model.cpp DEPS mambosim::model LABELS physics)
mambosim_add_test(test_batch_plant SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/model/test/test_batch_plant.cpp DEPS mambosim::model LABELS physics)
mambosim_add_test(test_allocator SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/model/test/test_allocator.cpp DEPS mambosim::sim LABELS physics)
mambosim_add_test(test_engine SOURCES test_engine.cpp DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_pid SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/control/test/test_pid.cpp DEPS mambosim::control LABELS unit)
mambosim_add_test(test_pid_flight SOURCES test_pid_flight.cpp DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_config SOURCES test_config.cpp DEPS mambosim::scenario LABELS config)
mambosim_add_test(test_tgelqr_flight SOURCES test_tgelqr_flight.cpp DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_sweep SOURCES test_sweep.cpp DEPS mambosim::sweep LABELS sweep)
mambosim_add_test(test_robustness SOURCES test_robustness.cpp DEPS mambosim::sweep LABELS io)
mambosim_add_test(test_registry SOURCES test_registry.cpp DEPS mambosim::sweep LABELS config)
# Regression of tracking metrics against tests/baselines (README there explains the tolerances),
# and the negative case: a tampered baseline must fail with exit code 1.
add_test(NAME regress_baselines COMMAND mambosim regress ${PROJECT_SOURCE_DIR}/tests/baselines)
set_tests_properties(regress_baselines PROPERTIES LABELS regress)
add_test(NAME regress_tampered_baseline
         COMMAND ${CMAKE_COMMAND} -DMAMBOSIM=$<TARGET_FILE:mambosim>
                 -DBASELINE=${PROJECT_SOURCE_DIR}/tests/baselines/pid_paper_lemniscate.yaml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/regress_tampered
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/regress_tampered.cmake)
set_tests_properties(regress_tampered_baseline PROPERTIES LABELS regress)
mambosim_add_test(test_min_snap SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/trajectory/test/test_min_snap.cpp DEPS mambosim::trajectory LABELS unit)
mambosim_add_test(test_care SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/control/test/test_care.cpp DEPS mambosim::control LABELS unit)
mambosim_add_test(test_flatness SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/control/test/test_flatness.cpp DEPS mambosim::control LABELS unit)
mambosim_add_test(test_error_state SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/control/test/test_error_state.cpp DEPS mambosim::control LABELS unit)
mambosim_add_test(test_attitude SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/control/test/test_attitude.cpp DEPS mambosim::control LABELS unit)
mambosim_add_test(test_tgelqr SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/control/test/test_tgelqr.cpp DEPS mambosim::control LABELS unit)
mambosim_add_test(test_fast_nvector SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/integrate/test/test_fast_nvector.cpp DEPS mambosim::integrate ${MAMBOSIM_SUNDIALS_LIBS} LABELS unit)
target_include_directories(test_fast_nvector SYSTEM BEFORE PRIVATE ${MAMBOSIM_SUNDIALS_INCLUDE_DIRS})
mambosim_add_test(test_number_format SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/io/test/test_number_format.cpp DEPS mambosim::io ${MAMBOSIM_FMT_LIBS} LABELS unit)
mambosim_add_test(test_file_archive SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/io/test/test_file_archive.cpp DEPS mambosim::io LABELS io)

# The reference command writes the documented columns (and reference.json for waypoints).
add_test(NAME cli_reference_waypoints
  COMMAND ${CMAKE_COMMAND} -DMAMBOSIM=$<TARGET_FILE:mambosim> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_reference -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_reference.cmake)
set_tests_properties(cli_reference_waypoints PROPERTIES LABELS config)
mambosim_add_test(test_outputs SOURCES test_outputs.cpp DEPS mambosim::scenario LABELS io)
mambosim_add_test(test_metric_table SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/metrics/test/test_metric_table.cpp DEPS mambosim::sweep nlohmann_json::nlohmann_json LABELS io)
mambosim_add_test(test_hardware_plant SOURCES test_hardware_plant.cpp DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_wind SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/model/test/test_wind.cpp DEPS mambosim::model LABELS physics)
mambosim_add_test(test_wind_flight SOURCES test_wind_flight.cpp DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_aerodynamics SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/model/test/test_aerodynamics.cpp DEPS mambosim::model LABELS physics)
mambosim_add_test(test_aerodynamics_flight SOURCES test_aerodynamics_flight.cpp DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_ground SOURCES test_ground.cpp DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_reference_samples SOURCES test_reference_samples.cpp DEPS mambosim::scenario LABELS physics)

# The Python package against the CLI (tests/test_python.py), with Debian's /usr/bin/python3.
if(MAMBOSIM_BUILD_PYTHON)
  add_test(NAME python_bindings
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${MAMBOSIM_PYTHON_DIR} MAMBOSIM=$<TARGET_FILE:mambosim>
            MAMBOSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1
            ${MAMBOSIM_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python.py)
  set_tests_properties(python_bindings PROPERTIES LABELS python)
  # The stepping API (Simulator, MamboEnv, VecSimulator) and the column table.
  add_test(NAME python_stepping
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${MAMBOSIM_PYTHON_DIR} MAMBOSIM=$<TARGET_FILE:mambosim>
            MAMBOSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1
            ${MAMBOSIM_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_stepping.py)
  set_tests_properties(python_stepping PROPERTIES LABELS python)
  # Threads and Ctrl-C (tests/test_python_threads.py; also run under ThreadSanitizer by scripts/test-tsan).
  add_test(NAME python_threads
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${MAMBOSIM_PYTHON_DIR} MAMBOSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            PYTHONDONTWRITEBYTECODE=1 ${MAMBOSIM_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_threads.py)
  set_tests_properties(python_threads PROPERTIES LABELS python TIMEOUT 900)
endif()

# Every docs/design.md §N citation names an existing section; nothing points outside the repository.
add_test(NAME doc_references COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/doc_references.cmake)
set_tests_properties(doc_references PROPERTIES LABELS unit)

# The sharded sweep scripts on real engines (label cluster; tests/cluster/sweep_cluster_test.sh):
# scripts/slurm/sweep.sbatch as a job array on a throw-away single-node Slurm, and
# scripts/parallel-sweep on GNU parallel, each interrupted once and re-run, each compared byte for
# byte with one unsharded run of scenarios/sweeps/pid_mass_wind.yaml. Without root or the cluster
# packages they skip (exit 77), except under CI=true, where they fail.
set(MAMBOSIM_CLUSTER_WORK ${CMAKE_CURRENT_BINARY_DIR}/cluster)
foreach(mode reference slurm parallel)
  add_test(NAME cluster_${mode}_sweep
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster/sweep_cluster_test.sh ${mode} ${MAMBOSIM_CLUSTER_WORK})
  set_tests_properties(cluster_${mode}_sweep PROPERTIES LABELS cluster TIMEOUT 300 SKIP_RETURN_CODE 77
                       ENVIRONMENT "MAMBOSIM=$<TARGET_FILE:mambosim>;SOURCE=${PROJECT_SOURCE_DIR}")
endforeach()
set_tests_properties(cluster_reference_sweep PROPERTIES FIXTURES_SETUP cluster_reference)
set_tests_properties(cluster_slurm_sweep cluster_parallel_sweep PROPERTIES FIXTURES_REQUIRED cluster_reference)

# The command line under hostile use: real processes, signals and file-system failures, every
# exit code of the README table (cli_robustness.sh says what each group checks).
foreach(group paths names sizes lock signals stale merge resume io codes lockfile streams baselines partial mixed journal
              jsonfiles)
  add_test(NAME cli_robustness_${group}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_robustness.sh $<TARGET_FILE:mambosim> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_robustness_${group} ${group})
  set_tests_properties(cli_robustness_${group} PROPERTIES LABELS cli TIMEOUT 120)
endforeach()

# scripts/build fails when a target fails to compile, whatever binaries are left from before.
add_test(NAME build_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_script.sh ${PROJECT_SOURCE_DIR}
                                   ${CMAKE_CURRENT_BINARY_DIR}/build_script)
set_tests_properties(build_script PROPERTIES LABELS cli TIMEOUT 60)

# Bad input: errors name where they are, nothing half-runs (docs/cli.md "Exit codes").
mambosim_add_test(test_input_errors SOURCES test_input_errors.cpp DEPS mambosim::sweep LABELS config)
# yaml-cpp directly: the archive's tree is checked against an independent YAML::Load of every shipped file.
mambosim_add_test(test_yaml SOURCES test_yaml.cpp DEPS mambosim::sweep ${MAMBOSIM_YAML_CPP_LIBS} LABELS config)
# main()'s exception → exit code mapping, compiled from the app's own source (exit 3 has no input).
mambosim_add_test(test_exit_codes SOURCES test_exit_codes.cpp ${PROJECT_SOURCE_DIR}/apps/mambosim/exit_code.cpp
                  DEPS mambosim::scenario ${MAMBOSIM_FMT_LIBS} LABELS io)
target_include_directories(test_exit_codes PRIVATE ${PROJECT_SOURCE_DIR}/apps/mambosim)
add_test(NAME cli_input_errors
  COMMAND ${CMAKE_COMMAND} -DMAMBOSIM=$<TARGET_FILE:mambosim> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_input_errors -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_input_errors.cmake)
set_tests_properties(cli_input_errors PROPERTIES LABELS config)

# output.format: npy holds exactly the CSV's values (numpy loads both; compared to the bit), for a
# full run and a decimated one that ends on a row decimation would have skipped.
add_test(NAME npy_matches_csv
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/npy_matches_csv.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR}/scenarios/paper_lemniscate.yaml ${CMAKE_CURRENT_BINARY_DIR}/npy_matches_csv
          --controller tgelqr)
add_test(NAME npy_matches_csv_decimated
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/npy_matches_csv.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR}/scenarios/waypoints_minsnap.yaml ${CMAKE_CURRENT_BINARY_DIR}/npy_matches_csv_decimated
          --set output.decimation=7)
# The estimator's column group (est_*, sensor readings) in both formats.
add_test(NAME npy_matches_csv_estimation
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/npy_matches_csv.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR}/scenarios/hardware_like.yaml ${CMAKE_CURRENT_BINARY_DIR}/npy_matches_csv_estimation
          --controller tgelqr --set duration=2)
set_tests_properties(npy_matches_csv npy_matches_csv_decimated npy_matches_csv_estimation PROPERTIES LABELS io)
mambosim_add_test(test_stats SOURCES test_stats.cpp DEPS mambosim::sweep LABELS sweep)
# tune: the known optimum of a small closed-loop problem, resume, tune-file errors (a few seconds).
mambosim_add_test(test_tune SOURCES test_tune.cpp DEPS mambosim::tune LABELS sweep)
# mambosim stats against numpy/scipy on real sweeps (pid_mass_wind; one with failing runs).
add_test(NAME stats_crosscheck
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/stats_crosscheck.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/stats_crosscheck)
set_tests_properties(stats_crosscheck PROPERTIES LABELS sweep)
# scripts/plot.py renders every figure kind (runs and sweeps, PNG and PDF) from real outputs.
add_test(NAME plot_figures
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_check.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plot_figures)
set_tests_properties(plot_figures PROPERTIES LABELS io)

# The scripts reading JSON outputs (plot.py, plot_runs.py, plot_hardware.py, drift-test,
# check-identical: scripts/json_file.py) refuse a cut-short, null, array or non-UTF-8 file in one
# line naming it.
add_test(NAME script_json
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/script_json_check.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/script_json)
set_tests_properties(script_json PROPERTIES LABELS io)

# scripts/animate.py: an MP4 and a GIF of two real runs, read back with ffprobe (codec, frames,
# size, duration) and decoded (not blank, both runs' colours, the vehicles moving; animate_check.py).
add_test(NAME animate_movie
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/animate_check.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/animate_movie)
set_tests_properties(animate_movie PROPERTIES LABELS io SKIP_RETURN_CODE 77)

# The documentation site: mkdocs build --strict over docs/ (no broken link, no page missing from the
# nav; tests/docs_site.sh). Skipped without Debian's mkdocs, except under CI=true.
add_test(NAME docs_site COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_site.sh ${PROJECT_SOURCE_DIR}
                               ${CMAKE_CURRENT_BINARY_DIR}/docs_site)
set_tests_properties(docs_site PROPERTIES LABELS docs SKIP_RETURN_CODE 77)

# mambosim view in a real browser: Debian's headless Chromium opens the page of two runs and of a
# hardware-like run with its estimator (tests/viewer_browser_check.py, viewer_browser.js): no
# console error, nothing fetched, every run loaded, the canvas not blank, the slider moving each
# vehicle to where its time series says; the screenshots stay in viewer_browser/.
add_test(NAME viewer_browser
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser_check.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR} ${MAMBOSIM_VIEWER_NODE_MODULES} ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser)
set_tests_properties(viewer_browser PROPERTIES LABELS viewer TIMEOUT 600 SKIP_RETURN_CODE 77)

# The library surface: install this build, build examples/custom_controller against the installed
# package and fly it (tests/example_consumer.cmake). The static release/CI build only: the
# sanitizer build's archives need the sanitizer runtime in every consumer.
if(MAMBOSIM_STATIC_DEPS AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME example_custom_controller
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_consumer -DCXX=${CMAKE_CXX_COMPILER}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/example_consumer.cmake)
  set_tests_properties(example_custom_controller PROPERTIES LABELS install)
  # The README's five-minute tour, every command as shown, in a fresh directory (it installs this
  # build and builds examples/plugins against it, hence here).
  add_test(NAME readme_tour
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_tour.py $<TARGET_FILE:mambosim>
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/readme_tour)
  set_tests_properties(readme_tour PROPERTIES LABELS "docs;install" TIMEOUT 900)
endif()
mambosim_add_test(test_sense SOURCES test_sense.cpp DEPS mambosim::scenario LABELS physics)
# Tests beside their module (lib/mambosim/<module>/test/).
mambosim_add_test(test_timeseries_columns SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/sim/test/test_timeseries_columns.cpp
                  DEPS mambosim::sim LABELS io)
mambosim_add_test(test_simulator SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/sim/test/test_simulator.cpp
                  DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_baselines SOURCES test_baselines.cpp DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_baselines_flight SOURCES test_baselines_flight.cpp DEPS mambosim::scenario LABELS physics)

# Flight logs (lib/mambosim/log): the Rolling Spider example flight through its mapping, the
# reader's errors on bad logs (MAT v5 fixtures written with libmatio), the estimator replay.
mambosim_add_test(test_log SOURCES test_log.cpp DEPS mambosim::log mambosim::scenario ${MAMBOSIM_MATIO_LIBS} LABELS io)
if(MAMBOSIM_MATIO_INCLUDE_DIRS)
  target_include_directories(test_log PRIVATE ${MAMBOSIM_MATIO_INCLUDE_DIRS})
endif()

# The flight-log commands on logs too short for them, and fly-log's --start (tests/cli_log.sh).
add_test(NAME cli_log
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_log.sh $<TARGET_FILE:mambosim> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_log)
set_tests_properties(cli_log PROPERTIES LABELS cli)

# Controller plugins: the example and hostile plugins (tests/plugins), loaded by test_plugin.
add_subdirectory(plugins)
mambosim_add_test(test_plugin SOURCES test_plugin.cpp DEPS mambosim::scenario LABELS config)
target_compile_definitions(test_plugin PRIVATE MAMBOSIM_TEST_PLUGIN_DIR="${MAMBOSIM_TEST_PLUGIN_DIR}")
add_dependencies(test_plugin geometric_c geometric_cpp hostile_ok hostile_abi hostile_no_symbol hostile_nan
                 hostile_error hostile_level hostile_attitude hostile_create hostile_sleep hostile_throwing
                 hostile_abi1 hostile_sensors hostile_null_params sensor_probe flight_code)
# `controller: {type: plugin, ...}` through every command of the CLI (tests/cli_plugin.sh).
add_test(NAME cli_plugin
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_plugin.sh $<TARGET_FILE:mambosim> ${PROJECT_SOURCE_DIR}
                 ${MAMBOSIM_TEST_PLUGIN_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_plugin)
set_tests_properties(cli_plugin PROPERTIES LABELS cli TIMEOUT 300)
# Controllers written in Python (tests/test_python_controller.py) against the C and C++ plugins
# flown by the CLI: the same runs bit for bit, sweeps in worker processes, hostile controllers.
if(MAMBOSIM_BUILD_PYTHON)
  add_test(NAME python_controllers
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${MAMBOSIM_PYTHON_DIR} MAMBOSIM=$<TARGET_FILE:mambosim>
            MAMBOSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR} MAMBOSIM_PLUGIN_DIR=${MAMBOSIM_TEST_PLUGIN_DIR}
            PYTHONDONTWRITEBYTECODE=1 ${MAMBOSIM_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_controller.py)
  set_tests_properties(python_controllers PROPERTIES LABELS python TIMEOUT 300)
endif()
# The example plugins built against the installed package and flown by the installed CLI and
# Python package (tests/example_plugins.cmake); the static release/CI build only, as
# example_custom_controller.
if(MAMBOSIM_STATIC_DEPS AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(_python_arg "")
  if(TARGET mambosim_python)
    set(_python_arg -DPYTHON=${MAMBOSIM_PYTHON_EXECUTABLE})
  endif()
  add_test(NAME example_plugins
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_plugins -DCC=${CMAKE_C_COMPILER} -DCXX=${CMAKE_CXX_COMPILER}
            ${_python_arg} -P ${CMAKE_CURRENT_SOURCE_DIR}/example_plugins.cmake)
  set_tests_properties(example_plugins PROPERTIES LABELS install TIMEOUT 600)
endif()

# scripts/benchmark-suite: a re-flown subset equals the committed docs/benchmark/benchmark.csv bit for
# bit, and the README's comparison table is rendered from it (tests/benchmark_check.py).
add_test(NAME benchmark_suite
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/benchmark_check.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/benchmark_suite)
set_tests_properties(benchmark_suite PROPERTIES LABELS sweep)
# docs/configuration.md's generated part against the schema (lib/mambosim/scenario/test).
mambosim_add_test(test_configuration_docs SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/scenario/test/test_configuration_docs.cpp
                  DEPS mambosim::scenario LABELS config)
# docs/sweeps.md's generated part against the sweep, tune and baseline readers (lib/mambosim/tune/test).
mambosim_add_test(test_study_file_docs SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/tune/test/test_study_file_docs.cpp
                  DEPS mambosim::tune LABELS config)
# The registry's contract over every registered controller type (lib/mambosim/scenario/test).
mambosim_add_test(test_controller_contract SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/scenario/test/test_controller_contract.cpp
                  DEPS mambosim::scenario LABELS config)
target_compile_definitions(test_controller_contract PRIVATE MAMBOSIM_TEST_PLUGIN_DIR="${MAMBOSIM_TEST_PLUGIN_DIR}")
add_dependencies(test_controller_contract geometric_c)
# The Reference contract over every registered reference type (lib/mambosim/trajectory/test); its
# round trip through resolved.yaml needs the scenario schema.
mambosim_add_test(test_reference_contract SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/trajectory/test/test_reference_contract.cpp
                  DEPS mambosim::scenario LABELS physics)
mambosim_add_test(test_scenario_edits SOURCES ${PROJECT_SOURCE_DIR}/lib/mambosim/scenario/test/test_scenario_edits.cpp
                  DEPS mambosim::scenario LABELS config)
# scripts/drift-test: its per-period RMSE recomputed from the run's timeseries, and the drift it shows
# (none with the data-derived sensors, > 2× per lap with the old assumed residuals; tests/drift_test_check.py).
add_test(NAME drift_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/drift_test_check.py $<TARGET_FILE:mambosim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/drift_test)
set_tests_properties(drift_test PROPERTIES LABELS physics)
