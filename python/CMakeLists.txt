# The Python package `mambosim`: python/mambosim/__init__.py and the extension _mambosim, both put
# in <build dir>/python/mambosim, so `PYTHONPATH=<build dir>/python python3 -c "import mambosim"`.
#
# The extension links the same mambosim libraries as the executable (they are compiled -fPIC
# already, for the static-PIE executable) and Debian's SUNDIALS archives (also PIC). Only yaml-cpp's
# archive is not position-independent, so the extension takes the shared libyaml-cpp instead
# (MAMBOSIM_SHARED_YAML_CPP, cmake/MambosimDeps.cmake): nothing is compiled twice, and the
# executable's link line and bytes do not change.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, which has python3-numpy
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(MAMBOSIM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "PYTHONPATH for import mambosim")
set(MAMBOSIM_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter the package is built for")

# NO_EXTRAS: no link-time optimisation (a slower CI link for nothing: the time is spent in the
# library, compiled as for the executable) and no stripping; symbols stay hidden.
pybind11_add_module(mambosim_python MODULE NO_EXTRAS mambosim_module.cpp simulator_binding.cpp
                    bindings_controllers.cpp py_controller.cpp)
target_link_libraries(mambosim_python PRIVATE mambosim::tune mambosim::sweep mambosim::scenario)
target_compile_definitions(mambosim_python PRIVATE MAMBOSIM_DATA_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(mambosim_python PRIVATE -Wl,--exclude-libs,ALL)  # archives' symbols stay private
set_target_properties(mambosim_python PROPERTIES
  OUTPUT_NAME _mambosim
  LIBRARY_OUTPUT_DIRECTORY ${MAMBOSIM_PYTHON_DIR}/mambosim
  MAMBOSIM_SHARED_YAML_CPP ON)
mambosim_warnings(mambosim_python)

configure_file(mambosim/__init__.py ${MAMBOSIM_PYTHON_DIR}/mambosim/__init__.py COPYONLY)
configure_file(mambosim/envs.py ${MAMBOSIM_PYTHON_DIR}/mambosim/envs.py COPYONLY)
configure_file(mambosim/_controllers.py ${MAMBOSIM_PYTHON_DIR}/mambosim/_controllers.py COPYONLY)

# `cmake --install` puts the package in <prefix>/lib/python3/dist-packages/mambosim (Debian's
# layout for packages of the system interpreter): PYTHONPATH=<prefix>/lib/python3/dist-packages.
include(GNUInstallDirs)
install(TARGETS mambosim_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/mambosim)
install(FILES mambosim/__init__.py mambosim/_controllers.py mambosim/envs.py
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/mambosim)
