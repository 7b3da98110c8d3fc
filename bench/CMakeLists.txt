add_executable(mambosim_microbench microbench.cpp)
target_link_libraries(mambosim_microbench PRIVATE mambosim::scenario benchmark::benchmark)
target_compile_definitions(mambosim_microbench PRIVATE MAMBOSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mambosim_warnings(mambosim_microbench)

# The process-time floor of a run (fixed-step RK4, same flight, same CSV), linked like mambosim.
add_executable(rk4_floor rk4_floor.cpp)
target_link_libraries(rk4_floor PRIVATE mambosim::scenario)
target_compile_definitions(rk4_floor PRIVATE MAMBOSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mambosim_warnings(rk4_floor)
mambosim_static_executable(rk4_floor)

# VecSimulator's vehicle-steps per second (docs/performance.md).
add_executable(mambosim_vecbench vec_simulator.cpp)
target_link_libraries(mambosim_vecbench PRIVATE mambosim::scenario benchmark::benchmark)
target_compile_definitions(mambosim_vecbench PRIVATE MAMBOSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mambosim_warnings(mambosim_vecbench)

# A controller plugin against the same controller built in (docs/performance.md): needs the
# example plugins, built with the tests (tests/plugins).
if(TARGET geometric_c)
  add_executable(plugin_overhead plugin_overhead.cpp)
  target_link_libraries(plugin_overhead PRIVATE mambosim::scenario)
  target_compile_definitions(plugin_overhead PRIVATE MAMBOSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GEOMETRIC_C="$<TARGET_FILE:geometric_c>" GEOMETRIC_CPP="$<TARGET_FILE:geometric_cpp>"
    HOVER_C="$<TARGET_FILE:hostile_ok>")
  add_dependencies(plugin_overhead geometric_c geometric_cpp hostile_ok)
  mambosim_warnings(plugin_overhead)
  mambosim_static_executable(plugin_overhead)
endif()
