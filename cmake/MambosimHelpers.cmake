# Warnings for every mambosim target.
function(mambosim_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  if(MAMBOSIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# mambosim_add_library(NAME SOURCES... DEPS ...) -> target mambosim_NAME, alias mambosim::NAME.
function(mambosim_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(mambosim_${name} ${ARG_SOURCES})
  add_library(mambosim::${name} ALIAS mambosim_${name})
  set_target_properties(mambosim_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(mambosim_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(mambosim_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  mambosim_warnings(mambosim_${name})
  # Position-independent for the Python extension, but no symbol of ours is interposed: without
  # this, -fPIC forbids inlining one exported function into another of the same file (the plant
  # derivative's rotor wrench, the error state's Log, the engine's state packing).
  target_compile_options(mambosim_${name} PRIVATE -fno-semantic-interposition)
  set_property(GLOBAL APPEND PROPERTY MAMBOSIM_LIBRARIES mambosim_${name})
endfunction()

# mambosim_add_test(NAME SOURCES... DEPS ... [LABELS ...]) -> a GoogleTest executable registered with ctest.
function(mambosim_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MAMBOSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # test_helpers.h, mambo_table.h
  mambosim_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
