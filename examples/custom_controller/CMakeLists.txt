# A small consumer of the installed mambosim package:
#   cmake -S examples/custom_controller -B build/example -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build/example && build/example/custom_controller SCENARIO.yaml geometric.yaml
cmake_minimum_required(VERSION 3.22)
project(mambosim_custom_controller LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(mambosim REQUIRED)
add_executable(custom_controller main.cpp)
target_link_libraries(custom_controller PRIVATE mambosim::mambosim)
# Debian's yaml-cpp archive is not position-independent: a PIE consumer links the shared library
# (the property is read by the link interface of mambosim::io, cmake/MambosimDeps.cmake).
set_target_properties(custom_controller PROPERTIES MAMBOSIM_SHARED_YAML_CPP ON)
