# One target per module; dependencies point one way (docs/contributing.md, "Module dependencies"):
# math ← model ← control ← sim ← metrics ← scenario ← sweep ← tune, with io (file formats, on
# math and schema) under sim, trajectory (math) under control, integrate (math + SUNDIALS, not the model)
# under sim and metrics (whose table reads CVODE's counters), and sense (sensors and estimators,
# on model) under sim.
add_subdirectory(mambosim/math)
add_subdirectory(mambosim/schema)
add_subdirectory(mambosim/model)
add_subdirectory(mambosim/sense)
add_subdirectory(mambosim/integrate)
add_subdirectory(mambosim/trajectory)
add_subdirectory(mambosim/control)
add_subdirectory(mambosim/io)
add_subdirectory(mambosim/sim)
add_subdirectory(mambosim/metrics)
add_subdirectory(mambosim/log)
add_subdirectory(mambosim/scenario)
add_subdirectory(mambosim/sweep)
add_subdirectory(mambosim/tune)

# mambosim::mambosim, the umbrella target a library user links (examples/custom_controller):
# every module, through sweep and tune. Installed and exported with them (cmake/MambosimInstall.cmake).
add_library(mambosim_mambosim INTERFACE)
add_library(mambosim::mambosim ALIAS mambosim_mambosim)
set_target_properties(mambosim_mambosim PROPERTIES EXPORT_NAME mambosim)
target_link_libraries(mambosim_mambosim INTERFACE mambosim::sweep mambosim::tune)
set_property(GLOBAL APPEND PROPERTY MAMBOSIM_LIBRARIES mambosim_mambosim)

# mambosim::plugin, what a controller plugin builds against (docs/plugins.md): the C ABI
# <mambosim/plugin.h> and the header-only C++ layer <mambosim/plugin_cpp.h> (with Eigen); no
# library of mambosim is linked into a plugin.
add_library(mambosim_plugin INTERFACE)
add_library(mambosim::plugin ALIAS mambosim_plugin)
set_target_properties(mambosim_plugin PROPERTIES EXPORT_NAME plugin)
target_include_directories(mambosim_plugin INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mambosim_plugin INTERFACE Eigen3::Eigen)
set_property(GLOBAL APPEND PROPERTY MAMBOSIM_LIBRARIES mambosim_plugin)
