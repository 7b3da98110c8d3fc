// Google Benchmark micro-benchmarks: plant derivative, controller steps, one engine control period.
#include <benchmark/benchmark.h>

#include "io/config.h"
#include "io/output.h"
#include "model/vehicle.h"
#include "sim/engine.h"

namespace mambosim {
namespace {

ScenarioConfig Load(const std::string& name, const std::string& controller = "") {
  LoadOptions o;
  o.controller = controller;
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return LoadScenario(std::string(MAMBOSIM_SOURCE_DIR) + "/scenarios/" + name + ".yaml", o);
}

void BM_PlantDerivative(benchmark::State& st) {
  const ScenarioConfig c = Load("paper_lemniscate");
  const VehicleParams v = BuildVehicle(c.vehicle);
  const auto ref = BuildReference(c.reference);
  const State x = BuildInitialState(c, v, *ref);
  const Vector4d cmd = Vector4d::Constant(Hover(v).command);
  for (auto _ : st) {
    StateDerivative d = CalcTimeDerivatives(v, x, cmd);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_PlantDerivative);

void ControllerStep(benchmark::State& st, const std::string& controller) {
  const ScenarioConfig c = Load("paper_lemniscate", controller);
  const VehicleParams v = BuildVehicle(c.vehicle);
  const auto ref = BuildReference(c.reference);
  auto ctrl = BuildController(c.controller, BuildControllerModel(v, c.controller.model));
  const State x = BuildInitialState(c, v, *ref);
  double t = 0.0;
  for (auto _ : st) {
    const FlatOutput f = ref->Evaluate(t);
    ControlOutput u = ctrl->Step(t, x, f);
    benchmark::DoNotOptimize(u);
    t += 0.005;
    if (t > 25.0) t = 0.0;
  }
}
void BM_PidStep(benchmark::State& st) { ControllerStep(st, "pid"); }
BENCHMARK(BM_PidStep);

// A whole paper_lemniscate run divided by its 5000 control periods.
void BM_EngineRun(benchmark::State& st, const std::string& controller) {
  const ScenarioConfig c = Load("paper_lemniscate", controller);
  for (auto _ : st) {
    RunResult r = RunScenario(c);
    benchmark::DoNotOptimize(r);
  }
  st.counters["period_us"] = benchmark::Counter(5000.0, benchmark::Counter::kIsIterationInvariantRate |
                                                            benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_EngineRun, pid, std::string("pid"))->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mambosim

BENCHMARK_MAIN();
