mambosim_add_library(model SOURCES vehicle.cpp mixer.cpp allocator.cpp wind.cpp aerodynamics.cpp ground.cpp loads.cpp batch_plant.cpp DEPS mambosim::math mambosim::schema)
# The batched plant's loops over vehicles take a square root per vehicle: without errno to set, GCC
# vectorises it (sqrtpd); the results are the same IEEE square roots.
set_source_files_properties(batch_plant.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
