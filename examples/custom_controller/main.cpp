// A consumer of the installed mambosim package: registers its own controller by name, loads a
// shipped scenario with it, flies it and prints the metrics. Built and run by ctest
// (tests/CMakeLists.txt, example_custom_controller) against `cmake --install`'s tree.
//
//   custom_controller SCENARIO.yaml CONTROLLER.yaml [OUT_DIR]
//
// Exits 0 when the run completed with a 3-D position RMSE below 0.1 m, 1 otherwise, 2 on a
// configuration error (printed with its file, line and key).

#include <cstdio>
#include <exception>

#include "geometric_controller.h"
#include <mambosim/scenario/config.h>
#include <mambosim/scenario/output.h>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml CONTROLLER.yaml [OUT_DIR]\n", argv[0]);
    return 2;
  }
  example::RegisterGeometricController();
  try {
    mambosim::LoadOptions options;
    options.controller = argv[2];
    const mambosim::Scenario scenario = mambosim::LoadScenario(argv[1], options);  // loaded, checked, built
    const mambosim::RunResult r =
        argc > 3 ? mambosim::RunToDirectory(argv[3], scenario) : mambosim::RunScenario(scenario);
    std::printf("%s with %s: %s, position RMSE %.4g m (x %.4g, y %.4g, z %.4g), %d samples\n",
                r.report.scenario.c_str(), r.report.controller.c_str(), mambosim::ToString(r.report.status).c_str(),
                r.report.metrics.rmse_position_3d, r.report.metrics.rmse_position.x(),
                r.report.metrics.rmse_position.y(), r.report.metrics.rmse_position.z(), r.report.metrics.samples);
    constexpr double kGoodTrackingM = 0.1;  // m: a lemniscate tracked with acceleration feed-forward (the PID: 0.45 m)
    return r.report.status == mambosim::RunStatus::kCompleted && r.report.metrics.rmse_position_3d < kGoodTrackingM
               ? 0 : 1;
  } catch (const mambosim::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
