# ctest example_plugins: `cmake --install` this build into a fresh prefix, build examples/plugins
# (the C and C++ plugins) against the installed package with no path into this build tree, and fly
# them with the installed CLI: paper_lemniscate and hardware_like_indoor by both plugins (the same
# arithmetic: byte-identical time series), a 20-seed sweep, stats and compare over it, a regression
# baseline that passes and fails when the gain changes, and the Python controller example through
# the installed Python package.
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
