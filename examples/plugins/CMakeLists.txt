# The example controller plugins, built against the installed mambosim package (docs/plugins.md):
#   cmake -S examples/plugins -B examples/plugins/build -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build examples/plugins/build
#   mambosim run <prefix>/share/mambosim/scenarios/paper_lemniscate.yaml --controller examples/plugins/geometric_c.yaml
# A plugin links nothing of mambosim: mambosim::plugin gives <mambosim/plugin.h>,
# <mambosim/plugin_cpp.h> and Eigen's include paths.
cmake_minimum_required(VERSION 3.22)
project(mambosim_example_plugins LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(mambosim REQUIRED)
add_library(geometric_c MODULE geometric.c)
target_link_libraries(geometric_c PRIVATE mambosim::plugin m)
add_library(geometric_cpp MODULE geometric.cpp)
target_link_libraries(geometric_cpp PRIVATE mambosim::plugin)
# Only mambosim_plugin is exported (MAMBOSIM_PLUGIN_EXPORT).
set_target_properties(geometric_c geometric_cpp PROPERTIES C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)
# A whole flight code on the raw sensors in the shape of Simulink Embedded Coder output
# (flight_code.c/.h, rtU/rtY, flight_code_initialize/flight_code_step) and its plugin wrapper.
add_library(flight_code MODULE flight_code.c flight_code_plugin.c)
target_link_libraries(flight_code PRIVATE mambosim::plugin m)
set_target_properties(flight_code PROPERTIES C_VISIBILITY_PRESET hidden)
