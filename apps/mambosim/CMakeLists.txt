add_executable(mambosim main.cpp cmd_run.cpp cmd_analysis.cpp cmd_sweep.cpp cmd_bench.cpp)
target_link_libraries(mambosim PRIVATE mambosim::io mambosim::sweep CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(mambosim PRIVATE MAMBOSIM_DATA_DIR="${PROJECT_SOURCE_DIR}")
mambosim_warnings(mambosim)
