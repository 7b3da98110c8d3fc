# ctest example_custom_controller: `cmake --install` this build into a fresh prefix, configure and
# build examples/custom_controller against the installed package (find_package(mambosim),
# mambosim::mambosim), and fly the installed paper_lemniscate scenario with its registered controller.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK=... -DCXX=... -P example_consumer.cmake
file(REMOVE_RECURSE "${WORK}")
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()
step("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK}/prefix")
step("configure the example" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/custom_controller" -B "${WORK}/build"
     -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release)
step("build the example" ${CMAKE_COMMAND} --build "${WORK}/build")
step("fly the example" "${WORK}/build/custom_controller" "${WORK}/prefix/share/mambosim/scenarios/paper_lemniscate.yaml"
     "${SOURCE_DIR}/examples/custom_controller/geometric.yaml" "${WORK}/out")
message(STATUS "${step_output}")
foreach(f timeseries.csv metrics.json resolved.yaml)
  if(NOT EXISTS "${WORK}/out/${f}")
    message(FATAL_ERROR "the example wrote no ${f}")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
