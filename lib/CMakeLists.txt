# One target per module; dependencies point one way (docs/contributing.md, "Module dependencies"):
# math ← model ← control ← metrics ← sim ← io ← sweep ← tune, with trajectory (math) under control and
# integrate (math + SUNDIALS, not the model) under sim.
add_subdirectory(math)
add_subdirectory(model)
add_subdirectory(integrate)
add_subdirectory(trajectory)
add_subdirectory(control)
add_subdirectory(metrics)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(sweep)
add_subdirectory(tune)
