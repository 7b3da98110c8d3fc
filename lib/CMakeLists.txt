# One target per module; dependencies point one way (docs/contributing.md, "Module dependencies"):
# math ← model ← control ← metrics ← sim ← io ← sweep ← tune, with trajectory (math) under control and
# integrate (math + SUNDIALS, not the model) under sim.
# sense (sensors and estimators, on model) sits under metrics and sim.
add_subdirectory(math)
add_subdirectory(model)
add_subdirectory(sense)
add_subdirectory(integrate)
add_subdirectory(trajectory)
add_subdirectory(control)
add_subdirectory(metrics)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(sweep)
add_subdirectory(tune)

# mambosim::mambosim, the umbrella target a library user links (examples/custom_controller):
# every module, through sweep and tune. Installed and exported with them (cmake/MambosimInstall.cmake).
add_library(mambosim_mambosim INTERFACE)
add_library(mambosim::mambosim ALIAS mambosim_mambosim)
set_target_properties(mambosim_mambosim PROPERTIES EXPORT_NAME mambosim)
target_link_libraries(mambosim_mambosim INTERFACE mambosim::sweep mambosim::tune)
set_property(GLOBAL APPEND PROPERTY MAMBOSIM_LIBRARIES mambosim_mambosim)
