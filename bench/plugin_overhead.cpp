// What a controller plugin costs over the same controller built in (docs/plugins.md,
// docs/performance.md): flies a shipped scenario RUNS times with the geometric controller of
// examples/plugins built in (geometric_scalar.h) or through the C or C++ plugin, or the trivial
// hover controller (thrust m g, no torque) built in or as a C plugin. Whole runs, no output files;
// prints the last run's final position so nothing is optimised away. Time it as a process
// (paired A/B runs) or count its instructions (valgrind --tool=callgrind).
//
//   plugin_overhead MODE RUNS [SCENARIO]   MODE: builtin | c | cpp | hover_builtin | hover_c
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "../examples/plugins/geometric_scalar.h"
#include <mambosim/control/plugin_loader.h>
#include <mambosim/scenario/config.h>
#include <mambosim/sim/engine.h>

namespace {

using namespace mambosim;

// The trivial controller of tests/plugins/hostile.c (hostile_ok), built in.
class TrivialHover final : public Controller {
 public:
  explicit TrivialHover(const VehicleParams& model) : model_(model), weight_(model.mass * model.gravity) {}
  Wrench Step(double, const State&, const FlatOutput&) override {
    Wrench w;
    w.thrust = weight_;
    return w;
  }
  const VehicleParams& model() const override { return model_; }
  void Reset() override {}
  std::string Name() const override { return "hover"; }

 private:
  VehicleParams model_;
  double weight_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s builtin|c|cpp|hover_builtin|hover_c RUNS [SCENARIO]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  const int runs = std::atoi(argv[2]);
  LoadOptions o;
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  const Scenario s = LoadScenario(argc > 3 ? argv[3] : MAMBOSIM_SOURCE_DIR "/scenarios/paper_lemniscate.yaml", o);
  const double ts = s.config().sim.ts;
  std::shared_ptr<const PluginControllerType> plugin;
  if (mode == "c") plugin = PluginControllerType::Load(GEOMETRIC_C, "geometric_c");
  if (mode == "cpp") plugin = PluginControllerType::Load(GEOMETRIC_CPP, "geometric_cpp");
  if (mode == "hover_c") plugin = PluginControllerType::Load(HOVER_C, "hostile");
  if (!plugin && mode != "builtin" && mode != "hover_builtin") {
    std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
    return 2;
  }
  const State x0 = BuildInitialState(s.config(), s.plant(), s.reference());
  SampleOutput output;
  output.keep_log = false;
  double last = 0.0;
  std::string status;
  for (int i = 0; i < runs; ++i) {
    std::unique_ptr<Controller> c;
    if (mode == "builtin") c = std::make_unique<example::GeometricScalar>(2.0, 0.9, 20.0, 0.8, s.model());
    else if (mode == "hover_builtin") c = std::make_unique<TrivialHover>(s.model());
    else if (mode == "hover_c") c = plugin->Make({1.0}, s.model(), ts);
    else c = plugin->Make({2.0, 0.9, 20.0, 0.8}, s.model(), ts);
    State end;
    output.sink = [&end](const Sample& sample) { end = sample.x; };
    const SimResult r = Simulate(s.plant(), *c, s.reference(), x0, s.config().sim, output);
    last = end.p_I.x() + end.p_I.y() + end.p_I.z();
    status = ToString(r.status);
  }
  std::printf("%s: %d runs, last %s, final x+y+z %.17g m\n", mode.c_str(), runs, status.c_str(), last);
  return 0;
}
