// VecSimulator throughput (docs/performance.md): vehicle-steps per second of n vehicles of the
// nominal paper_lemniscate plant (CVODE, the shipped tolerances) stepped together at the position
// level (the Simulink FCS's loops below it), on 2 threads, n = 1, 16, 256, 4096. One iteration is
// one control period of all n vehicles; a vehicle that flew the whole 25 s is reset (counted).
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <mambosim/scenario/config.h>
#include <mambosim/sim/vec_simulator.h>

namespace mambosim {
namespace {

void BM_VecSimulatorStep(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const int threads = static_cast<int>(st.range(1));
  LoadOptions o;
  o.controller = "pid";
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  const Scenario s = LoadScenario(std::string(MAMBOSIM_SOURCE_DIR) + "/scenarios/paper_lemniscate.yaml", o);
  auto make = [&](std::size_t i) {
    return std::make_unique<Simulator>(s.plant(), s.model(), s.reference(), Reseeded(s.sim(), i),
                                       SampleOutput{false, {}});
  };
  VecSimulator vec(n, make, s.initial_state(), CommandLevel::kPosition, threads);
  std::vector<double> obs(n * kObservationSize), reward(n), actions(n * 4);
  std::vector<char> terminated(n), truncated(n);
  vec.Reset(obs.data());
  for (auto _ : st) {
    for (std::size_t i = 0; i < n; ++i) {
      const double* r = obs.data() + i * kObservationSize + 13;
      actions[4 * i] = r[0], actions[4 * i + 1] = r[1], actions[4 * i + 2] = r[2], actions[4 * i + 3] = r[9];
    }
    vec.Step(actions.data(), obs.data(), reward.data(), reinterpret_cast<bool*>(terminated.data()),
             reinterpret_cast<bool*>(truncated.data()));
    if (truncated[0] || terminated[0]) vec.Reset(obs.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_VecSimulatorStep)
    ->ArgsProduct({{1, 16, 256, 4096}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace
}  // namespace mambosim

BENCHMARK_MAIN();
