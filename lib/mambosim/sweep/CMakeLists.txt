# sweep: grid / random expansion, parallel runner, journal + resume, shards + merge, regression
# baselines. Sweep, tune and baseline files are structs whose keys are declared once through the
# Archive, read by io's FileReader (mambosim/io/file_archive.h); run_setup.h is what sweep and
# baseline files share (scenario, controller, overrides).
mambosim_add_library(sweep SOURCES sweep.cpp summary.cpp shard.cpp thread_pool.cpp progress.cpp journal.cpp
  sweep_json.cpp runner.cpp merge.cpp baseline.cpp stats.cpp run_setup.cpp
  DEPS mambosim::scenario
  PRIVATE_DEPS ${MAMBOSIM_FMT_LIBS} nlohmann_json::nlohmann_json Threads::Threads)
