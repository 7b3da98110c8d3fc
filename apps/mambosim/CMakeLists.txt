add_executable(mambosim main.cpp cmd_run.cpp cmd_analysis.cpp cmd_sweep.cpp cmd_tune.cpp cmd_bench.cpp cmd_view.cpp
               cmd_log.cpp run_labels.cpp exit_code.cpp)
target_link_libraries(mambosim PRIVATE mambosim::scenario mambosim::sweep mambosim::tune mambosim::log mambosim_viewer_assets CLI11::CLI11 ${MAMBOSIM_FMT_LIBS} nlohmann_json::nlohmann_json)
target_compile_definitions(mambosim PRIVATE MAMBOSIM_DATA_DIR="${PROJECT_SOURCE_DIR}")
mambosim_warnings(mambosim)
mambosim_static_executable(mambosim)
