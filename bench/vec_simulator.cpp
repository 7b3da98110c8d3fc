// VecSimulator throughput (docs/performance.md): vehicle-steps per second of n vehicles of one
// nominal scenario stepped together, n = 1, 16, 256, 4096, on 1 and 2 threads, with each
// integrator (0 = cvode: a Simulator per vehicle at the shipped tolerances; 1 = rk4: the batched
// plant, kDefaultRk4Substeps steps per period). One iteration is one control period (5 ms) of all
// n vehicles; a vehicle that flew the whole duration is reset (counted).
//   BM_Position: paper_lemniscate at the position level with the reference as setpoint (the
//     Simulink FCS's loops below it: the built-in PID), the actions written from the observations.
//   BM_Wrench: hover.yaml at the wrench level, every vehicle given the hover wrench (m g, 0): the
//     plant, the allocator and the observation alone.
//   mambosim_vecbench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <mambosim/scenario/config.h>
#include <mambosim/sim/vec_simulator.h>

namespace mambosim {
namespace {

Scenario Load(const std::string& name) {
  LoadOptions o;
  o.controller = "pid";
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return LoadScenario(std::string(MAMBOSIM_SOURCE_DIR) + "/scenarios/" + name + ".yaml", o);
}

VecOptions Options(const benchmark::State& st) {
  VecOptions vo;
  vo.threads = static_cast<int>(st.range(1));
  vo.integrator = st.range(2) ? VecIntegrator::kRk4 : VecIntegrator::kCvode;
  return vo;
}

void Run(benchmark::State& st, const Scenario& s, CommandLevel level, bool follow_reference) {
  const auto n = static_cast<std::size_t>(st.range(0));
  VecSimulator vec(n, s.plant(), s.model(), s.reference(), s.sim(), 0, s.initial_state(), level, Options(st));
  std::vector<double> obs(n * kObservationSize), reward(n), actions(n * 4);
  std::vector<char> terminated(n), truncated(n);
  vec.Reset(obs.data());
  const double hover = s.model().mass * s.model().gravity;
  for (std::size_t i = 0; i < n; ++i) actions[4 * i] = hover;
  for (auto _ : st) {
    if (follow_reference) {
      for (std::size_t i = 0; i < n; ++i) {
        const double* r = obs.data() + i * kObservationSize + 13;
        actions[4 * i] = r[0], actions[4 * i + 1] = r[1], actions[4 * i + 2] = r[2], actions[4 * i + 3] = r[9];
      }
    }
    vec.Step(actions.data(), obs.data(), reward.data(), reinterpret_cast<bool*>(terminated.data()),
             reinterpret_cast<bool*>(truncated.data()));
    if (truncated[0] || terminated[0]) vec.Reset(obs.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(n));
}

void BM_Position(benchmark::State& st) { Run(st, Load("paper_lemniscate"), CommandLevel::kPosition, true); }
void BM_Wrench(benchmark::State& st) { Run(st, Load("hover"), CommandLevel::kWrench, false); }

BENCHMARK(BM_Position)
    ->ArgsProduct({{1, 16, 256, 4096}, {1, 2}, {0, 1}})
    ->ArgNames({"n", "threads", "rk4"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_Wrench)
    ->ArgsProduct({{1, 16, 256, 4096}, {1, 2}, {0, 1}})
    ->ArgNames({"n", "threads", "rk4"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace
}  // namespace mambosim

BENCHMARK_MAIN();
