# The example plugins (examples/plugins) and hostile ones, built as shared libraries for
# test_plugin and the CLI tests; each links nothing of mambosim (mambosim::plugin: headers only).
function(mambosim_test_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEFINES" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mambosim::plugin)
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINES})
  set_target_properties(${name} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                                             C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
endfunction()
mambosim_test_plugin(geometric_c SOURCES ${PROJECT_SOURCE_DIR}/examples/plugins/geometric.c)
target_link_libraries(geometric_c PRIVATE m)
mambosim_test_plugin(geometric_cpp SOURCES ${PROJECT_SOURCE_DIR}/examples/plugins/geometric.cpp)
mambosim_test_plugin(flight_code SOURCES ${PROJECT_SOURCE_DIR}/examples/plugins/flight_code.c
                     ${PROJECT_SOURCE_DIR}/examples/plugins/flight_code_plugin.c)
target_link_libraries(flight_code PRIVATE m)
mambosim_test_plugin(hostile_ok SOURCES hostile.c)
foreach(kind ABI ABI1 NO_SYMBOL NAN ERROR BYTES LEVEL ATTITUDE CREATE SLEEP SENSORS NULL_PARAMS)
  string(TOLOWER ${kind} lower)
  mambosim_test_plugin(hostile_${lower} SOURCES hostile.c DEFINES HOSTILE_${kind})
endforeach()
mambosim_test_plugin(hostile_throwing SOURCES throwing.cpp)
# A flight code in name only, recording the readings it is given (test_plugin's sensor tests).
mambosim_test_plugin(sensor_probe SOURCES sensor_probe.cpp)
set(MAMBOSIM_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
