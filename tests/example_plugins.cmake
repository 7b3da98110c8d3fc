# ctest example_plugins: `cmake --install` this build into a fresh prefix, build examples/plugins
# (the C and C++ plugins and the whole flight code) against the installed package with no path into this build tree, and fly
# them with the installed CLI: paper_lemniscate and hardware_like_indoor by both plugins (the same
# arithmetic: byte-identical time series), a 20-seed sweep, stats and compare over it, a regression
# baseline that passes and fails when the gain changes, the flight code on the raw sensors
# (hardware_like_indoor, a hover, 20 seeds against pid and tgelqr with stats --paired), and the
# Python controller example through the installed Python package.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK=... -DCC=... -DCXX=... -DPYTHON=... -P example_plugins.cmake
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY "${WORK}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${out}${err}" PARENT_SCOPE)
endfunction()
function(expect_failure what code)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY "${WORK}")
  if(NOT rc EQUAL ${code})
    message(FATAL_ERROR "${what}: expected exit ${code}, got ${rc}:\n${out}\n${err}")
  endif()
  message(STATUS "${what}: exit ${code} as expected")
  set(step_output "${out}${err}" PARENT_SCOPE)
endfunction()
function(same_file a b what)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${a}" "${b}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: ${a} and ${b} differ")
  endif()
  message(STATUS "${what}: identical")
endfunction()

set(prefix "${WORK}/prefix")
step("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
set(mambosim "${prefix}/bin/mambosim")
set(share "${prefix}/share/mambosim")
step("configure the plugins" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/plugins" -B "${WORK}/build"
     -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_C_COMPILER=${CC} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release)
step("build the plugins" ${CMAKE_COMMAND} --build "${WORK}/build")

# Controller files beside the libraries (as examples/plugins/*.yaml, whose library: build/... is
# relative to the file that names it).
foreach(lang c cpp)
  file(READ "${SOURCE_DIR}/examples/plugins/geometric_${lang}.yaml" text)
  file(WRITE "${WORK}/geometric_${lang}.yaml" "${text}")
endforeach()

foreach(scenario paper_lemniscate hardware_like_indoor)
  foreach(lang c cpp)
    step("${scenario} with the ${lang} plugin" "${mambosim}" run "${share}/scenarios/${scenario}.yaml"
         --controller "${WORK}/geometric_${lang}.yaml" --out "${WORK}/runs/${scenario}-${lang}")
    file(READ "${WORK}/runs/${scenario}-${lang}/metrics.json" metrics)
    string(FIND "${metrics}" "\"status\": \"completed\"" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${scenario} with ${lang}: not completed:\n${metrics}")
    endif()
  endforeach()
  same_file("${WORK}/runs/${scenario}-c/timeseries.csv" "${WORK}/runs/${scenario}-cpp/timeseries.csv"
            "${scenario}: the C and C++ plugins' time series")
endforeach()

# A 20-seed Monte Carlo of the C plugin on the indoor hardware-like scenario, stats and compare.
set(seeds "1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20")
file(WRITE "${WORK}/seeds.yaml" "name: geometric_seeds
scenario: ${share}/scenarios/hardware_like_indoor.yaml
controller: ${WORK}/geometric_c.yaml
overrides: {controller.params.attitude_omega: 10}  # rad/s: softer on the estimator's noise
grid:
  zip:
    estimator.seed: [${seeds}]
    wind.dryden.seed: [${seeds}]
")
step("the 20-seed sweep" "${mambosim}" sweep "${WORK}/seeds.yaml" --out "${WORK}/sweep" --jobs 2)
file(STRINGS "${WORK}/sweep/summary.csv" rows)
list(LENGTH rows n)
if(NOT n EQUAL 21)
  message(FATAL_ERROR "summary.csv has ${n} lines, expected 21")
endif()
step("stats" "${mambosim}" stats "${WORK}/sweep" --metric rmse_position_3d_m)
message(STATUS "${step_output}")
step("compare" "${mambosim}" compare "${WORK}/runs/paper_lemniscate-c" "${WORK}/runs/paper_lemniscate-cpp")

# A regression baseline over the plugin: passes as recorded, fails when its gain changes.
file(WRITE "${WORK}/baselines/geometric_c.yaml" "scenario: ${share}/scenarios/paper_lemniscate.yaml
controller: ${WORK}/geometric_c.yaml
metrics:
  rmse_position_3d_m: {value: 0.0, rel_tol: 1e-9}
")
step("record the baseline" "${mambosim}" regress "${WORK}/baselines" --update)
step("regress" "${mambosim}" regress "${WORK}/baselines")
file(READ "${WORK}/geometric_c.yaml" text)
string(REPLACE "position_omega: 2.0" "position_omega: 2.5" text "${text}")
file(WRITE "${WORK}/geometric_c.yaml" "${text}")
expect_failure("regress after the gain changed" 1 "${mambosim}" regress "${WORK}/baselines")

# The whole flight code on the raw sensors (flight_code.c in the shape of Embedded Coder output,
# flight_code_plugin.c): hardware_like_indoor and a hover on its vehicle, sensors and air, then the
# 20 seeds against the built-in pid and tgelqr (common random numbers) and stats --paired.
file(READ "${SOURCE_DIR}/examples/plugins/flight_code.yaml" text)
file(WRITE "${WORK}/flight_code.yaml" "${text}")
foreach(case lemniscate hover)
  set(extra "")
  if(case STREQUAL "hover")
    set(extra --set "reference={type: hover, position: [0, 0, -1]}")
  endif()
  step("hardware_like_indoor (${case}) with the flight code" "${mambosim}" run "${share}/scenarios/hardware_like_indoor.yaml"
       --controller "${WORK}/flight_code.yaml" ${extra} --out "${WORK}/runs/flight_code-${case}")
  file(READ "${WORK}/runs/flight_code-${case}/metrics.json" metrics)
  string(JSON status GET "${metrics}" status)
  string(JSON rmse GET "${metrics}" rmse_position_3d_m)
  if(NOT status STREQUAL "completed" OR rmse GREATER 0.12)
    message(FATAL_ERROR "the flight code on hardware_like_indoor (${case}): ${status}, RMSE ${rmse} m (bound 0.12 m)")
  endif()
  message(STATUS "flight code, ${case}: position RMSE ${rmse} m")
endforeach()
file(WRITE "${WORK}/flight_code_seeds.yaml" "name: flight_code_seeds
scenario: ${share}/scenarios/hardware_like_indoor.yaml
grid:
  controller: [${WORK}/flight_code.yaml, ${share}/configs/controllers/pid.yaml, ${share}/configs/controllers/tgelqr.yaml]
  zip:
    estimator.seed: [${seeds}]
    wind.dryden.seed: [${seeds}]
")
step("the flight code's 20-seed sweep" "${mambosim}" sweep "${WORK}/flight_code_seeds.yaml" --out "${WORK}/fc_sweep" --jobs 2)
step("stats" "${mambosim}" stats "${WORK}/fc_sweep" --metric rmse_position_3d_m)
message(STATUS "${step_output}")
foreach(other pid tgelqr)
  step("stats --paired flight_code ${other}" "${mambosim}" stats "${WORK}/fc_sweep" --paired "${WORK}/flight_code.yaml"
       "${share}/configs/controllers/${other}.yaml")
  message(STATUS "${step_output}")
endforeach()
# Without onboard sensors it is refused at load, naming the controller section.
expect_failure("the flight code on the truth" 2 "${mambosim}" run "${share}/scenarios/paper_lemniscate.yaml"
               --controller "${WORK}/flight_code.yaml" --out "${WORK}/runs/fc_truth")
string(FIND "${step_output}" "flight_code.yaml:" at)
string(FIND "${step_output}" "estimator.type is truth" why)
if(at EQUAL -1 OR why EQUAL -1)
  message(FATAL_ERROR "the refusal does not name flight_code.yaml and why:\n${step_output}")
endif()

# A broken plugin is a configuration error naming the file and key, before anything flies.
file(WRITE "${WORK}/missing.yaml" "type: plugin\nlibrary: build/libnothing.so\nname: x\n")
expect_failure("a missing library" 2 "${mambosim}" run "${share}/scenarios/paper_lemniscate.yaml"
               --controller "${WORK}/missing.yaml" --out "${WORK}/runs/missing")
string(FIND "${step_output}" "missing.yaml:2" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the error does not name missing.yaml:2:\n${step_output}")
endif()
if(EXISTS "${WORK}/runs/missing")
  message(FATAL_ERROR "a refused configuration wrote ${WORK}/runs/missing")
endif()

# The Python controller through the installed package: the same flight as the C plugin's.
if(PYTHON)
  step("the Python controller" ${CMAKE_COMMAND} -E env "PYTHONPATH=${prefix}/lib/python3/dist-packages:${SOURCE_DIR}/examples/python_controller"
       "${PYTHON}" "${SOURCE_DIR}/examples/python_controller/fly.py" "${share}/scenarios/paper_lemniscate.yaml"
       "${WORK}/runs/paper_lemniscate-py")
  message(STATUS "${step_output}")
  same_file("${WORK}/runs/paper_lemniscate-c/timeseries.csv" "${WORK}/runs/paper_lemniscate-py/timeseries.csv"
            "paper_lemniscate: the C plugin's and the Python controller's time series")
endif()
file(REMOVE_RECURSE "${WORK}")
