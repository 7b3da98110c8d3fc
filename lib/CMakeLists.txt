# One target per module; dependencies point one way (docs/contributing.md, "Module dependencies"):
# math ← model ← control ← sim ← metrics ← scenario ← sweep ← tune, with io (file formats, on
# math) under sim, trajectory (math) under control, integrate (math + SUNDIALS, not the model)
# under sim and metrics (whose table reads CVODE's counters), and sense (sensors and estimators,
# on model) under sim.
add_subdirectory(mambosim/math)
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
