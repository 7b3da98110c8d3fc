add_executable(mambosim_microbench microbench.cpp)
target_link_libraries(mambosim_microbench PRIVATE mambosim::io benchmark::benchmark)
target_compile_definitions(mambosim_microbench PRIVATE MAMBOSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mambosim_warnings(mambosim_microbench)
