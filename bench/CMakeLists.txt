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
