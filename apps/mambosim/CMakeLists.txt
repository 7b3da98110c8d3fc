add_executable(mambosim main.cpp)
target_link_libraries(mambosim PRIVATE mambosim::io CLI11::CLI11 fmt::fmt)
target_compile_definitions(mambosim PRIVATE MAMBOSIM_DATA_DIR="${PROJECT_SOURCE_DIR}")
mambosim_warnings(mambosim)
