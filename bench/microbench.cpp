// Google Benchmark micro-benchmarks: plant derivative, controller steps, one engine control period,
// sampling a minimum-snap reference, the timeseries.csv writer and its number formatting.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <random>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <benchmark/benchmark.h>

#include <mambosim/scenario/config.h>
#include <mambosim/io/number_format.h>
#include <mambosim/scenario/output.h>
#include <mambosim/integrate/cvode_integrator.h>
#include <mambosim/model/allocator.h>
#include <mambosim/model/vehicle.h>
#include <mambosim/sim/engine.h>
#include <mambosim/trajectory/min_snap.h>

namespace mambosim {
namespace {

ScenarioConfig Load(const std::string& name, const std::string& controller = "") {
  LoadOptions o;
  o.controller = controller;
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return LoadScenarioConfig(std::string(MAMBOSIM_SOURCE_DIR) + "/scenarios/" + name + ".yaml", o);
}

void BM_PlantDerivative(benchmark::State& st) {
  const ScenarioConfig c = Load("paper_lemniscate");
  const VehicleParams v = BuildVehicle(c.vehicle);
  const auto ref = MakeReference(c.reference);
  const State x = BuildInitialState(c, v, *ref);
  const Vector4d cmd = Vector4d::Constant(Hover(v).command);
  for (auto _ : st) {
    StateDerivative d = CalcTimeDerivatives(v, x, cmd);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_PlantDerivative);

void ControllerStep(benchmark::State& st, const std::string& controller,
                    const std::vector<std::string>& overrides = {}) {
  LoadOptions o;
  o.controller = controller;
  o.overrides = overrides;
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  const ScenarioConfig c = LoadScenarioConfig(std::string(MAMBOSIM_SOURCE_DIR) + "/scenarios/paper_lemniscate.yaml", o);
  const VehicleParams v = BuildVehicle(c.vehicle);
  const auto ref = MakeReference(c.reference);
  auto ctrl = BuildController(c.controller, ControllerContext{BuildControllerModel(v, c.controller.model), c.sim.ts, OnboardSensors(c.sim)});
  const State x = BuildInitialState(c, v, *ref);
  double t = 0.0;
  for (auto _ : st) {
    const FlatOutput f = ref->Evaluate(t);
    Wrench u = ctrl->Step(t, x, f);
    benchmark::DoNotOptimize(u);
    t += 0.005;
    if (t > 25.0) {  // wrap around: controllers require time to go forward
      t = 0.0;
      ctrl->Reset();
    }
  }
}
void BM_PidStep(benchmark::State& st) { ControllerStep(st, "pid"); }
BENCHMARK(BM_PidStep);
void BM_TgElqrStep(benchmark::State& st) { ControllerStep(st, "tgelqr"); }
BENCHMARK(BM_TgElqrStep);
void BM_TgElqrIntegralStep(benchmark::State& st) { ControllerStep(st, "tgelqr_integral"); }
BENCHMARK(BM_TgElqrIntegralStep);
// Linearisation about the current reference: a CARE solve every step (issue 3's cost question).
void BM_TgElqrReferenceLinearisationStep(benchmark::State& st) {
  ControllerStep(st, "tgelqr", {"controller.lqr.linearisation=reference"});
}
BENCHMARK(BM_TgElqrReferenceLinearisationStep)->Unit(benchmark::kMicrosecond);

// A whole paper_lemniscate run divided by its 5000 control periods.
void BM_EngineRun(benchmark::State& st, const std::string& controller) {
  const Scenario scenario(Load("paper_lemniscate", controller));
  for (auto _ : st) {
    RunResult r = RunScenario(scenario);
    benchmark::DoNotOptimize(r);
  }
  st.counters["period_us"] = benchmark::Counter(5000.0, benchmark::Counter::kIsIterationInvariantRate |
                                                            benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_EngineRun, pid, std::string("pid"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EngineRun, tgelqr, std::string("tgelqr"))->Unit(benchmark::kMillisecond);

// One control period in isolation, as the engine does it: reference, controller step, saturation,
// CVODE to the next instant (the scenario's restart strategy), quaternion renormalisation. Unlike
// BM_EngineRun's period_us it excludes run setup, the sample log and the metrics. The flight is
// replayed from the start every 5000 periods (25 s).
void BM_EnginePeriod(benchmark::State& st, const std::string& controller) {
  const ScenarioConfig c = Load("paper_lemniscate", controller);
  const VehicleParams v = BuildVehicle(c.vehicle);
  const auto ref = MakeReference(c.reference);
  auto ctrl = BuildController(c.controller, ControllerContext{BuildControllerModel(v, c.controller.model), c.sim.ts, OnboardSensors(c.sim)});
  const State x0 = BuildInitialState(c, v, *ref);
  const bool with_rotors = v.motor_time_constant > 0.0;
  const Allocator allocator(ctrl->model(), v);
  Vector4d held = Vector4d::Zero();
  auto rhs = [&](double, const double* y, double* ydot) {
    PackDerivative(CalcTimeDerivatives(v, UnpackState(y, with_rotors), held), with_rotors, ydot);
  };
  Eigen::VectorXd y = PackState(x0, with_rotors);
  CvodeIntegrator integrator(static_cast<int>(y.size()), rhs, c.sim.integration.cvode);
  const long periods = std::lround(c.sim.duration / c.sim.ts);
  long k = 0;
  auto restart = [&] {
    y = PackState(x0, with_rotors);
    integrator.Reset(0.0, y);
    ctrl->Reset();
    k = 0;
  };
  restart();
  for (auto _ : st) {
    if (k == periods) {
      st.PauseTiming();
      restart();
      st.ResumeTiming();
    }
    const double t = static_cast<double>(k) * c.sim.ts;
    const State x = UnpackState(y.data(), with_rotors);
    const Allocation a = allocator.Allocate(ctrl->Step(t, x, ref->Evaluate(t)));
    ctrl->Allocated(a);
    held = a.motor_cmd;
    bool modified = false;
    const double q_norm = y.segment<4>(layout::kQ).norm();
    if (c.sim.integration.cvode.restart == CvodeRestart::kReinit || std::abs(q_norm - 1.0) > c.sim.integration.quaternion_tolerance) {
      y.segment<4>(layout::kQ) /= q_norm;
      modified = c.sim.integration.cvode.restart != CvodeRestart::kReinit;
    }
    const CvodeOutcome out = integrator.Advance(static_cast<double>(k + 1) * c.sim.ts, y, modified);
    if (!out.ok) st.SkipWithError(out.message.c_str());
    ++k;
  }
  st.counters["rhs_per_period"] = benchmark::Counter(
      static_cast<double>(integrator.stats().rhs_evals), benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_EnginePeriod, pid, std::string("pid"));
BENCHMARK_CAPTURE(BM_EnginePeriod, tgelqr, std::string("tgelqr"));

// Sampling a minimum-snap reference (p … s and yaw) of 10 random segments, as the engine and the
// controllers do once per control step.
void BM_WaypointEvaluate(benchmark::State& st) {
  WaypointParams p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i <= 10; ++i) p.waypoints_I.push_back(Vector3d(u(rng), u(rng), -1.0 + 0.3 * u(rng)));
  const WaypointReference ref(p);
  const double duration = ref.Duration();
  constexpr int kSamples = 1000;  // spread over the whole trajectory, every segment visited
  int k = 0;
  for (auto _ : st) {
    const FlatOutput f = ref.Evaluate(duration * k / kSamples);
    benchmark::DoNotOptimize(f);
    k = (k + 1) % (kSamples + 1);
  }
}
BENCHMARK(BM_WaypointEvaluate);

// Formatting timeseries.csv of a whole paper_lemniscate run (5001 rows), without the file write.
void BM_TimeseriesCsv(benchmark::State& st) {
  const RunResult r = RunScenario(Load("paper_lemniscate"));
  for (auto _ : st) {
    std::string csv = TimeseriesCsv(r.sim.log, 1);
    benchmark::DoNotOptimize(csv);
  }
  st.counters["rows"] = static_cast<double>(r.sim.log.size());
}
BENCHMARK(BM_TimeseriesCsv)->Unit(benchmark::kMillisecond);

// What `mambosim run` writes: the TG-ELQR paper_lemniscate log (5001 rows) to a file, atomically.
void BM_WriteTimeseriesCsv(benchmark::State& st) {
  const RunResult r = RunScenario(Load("paper_lemniscate", "tgelqr"));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("mambosim_bench_" + std::to_string(::getpid()) + ".csv")).string();
  for (auto _ : st) WriteTimeseriesCsv(path, r.sim.log, 1);
  std::filesystem::remove(path);
  st.counters["rows"] = static_cast<double>(r.sim.log.size());
}
BENCHMARK(BM_WriteTimeseriesCsv)->Unit(benchmark::kMillisecond);

// The same log as timeseries.npy (output.format: npy): its bytes, and the file written atomically.
void BM_TimeseriesNpy(benchmark::State& st) {
  const RunResult r = RunScenario(Load("paper_lemniscate", "tgelqr"));
  for (auto _ : st) {
    std::string npy = TimeseriesCsv(r.sim.log, 1, TimeseriesFormat::kNpy);
    benchmark::DoNotOptimize(npy);
  }
  st.counters["rows"] = static_cast<double>(r.sim.log.size());
}
BENCHMARK(BM_TimeseriesNpy)->Unit(benchmark::kMillisecond);

void BM_WriteTimeseriesNpy(benchmark::State& st) {
  const RunResult r = RunScenario(Load("paper_lemniscate", "tgelqr"));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("mambosim_bench_" + std::to_string(::getpid()) + ".npy")).string();
  for (auto _ : st) WriteTimeseriesCsv(path, r.sim.log, 1, TimeseriesFormat::kNpy);
  std::filesystem::remove(path);
  st.counters["rows"] = static_cast<double>(r.sim.log.size());
}
BENCHMARK(BM_WriteTimeseriesNpy)->Unit(benchmark::kMillisecond);

// The 210,042 numbers of that log's CSV, parsed back, in file order.
std::vector<double> LoggedNumbers() {
  const RunResult r = RunScenario(Load("paper_lemniscate", "tgelqr"));
  const std::string csv = TimeseriesCsv(r.sim.log, 1);
  std::vector<double> numbers;
  for (const char* p = csv.c_str() + csv.find('\n') + 1; *p != '\0';) {
    char* end = nullptr;
    numbers.push_back(std::strtod(p, &end));
    p = end + 1;  // past ',' or '\n'
  }
  return numbers;
}

// Time per number, shown in seconds (e.g. 13.5n).
benchmark::Counter PerNumber(std::size_t count) {
  return benchmark::Counter(static_cast<double>(count),
                            benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Shortest round-trip formatting of those numbers, each followed by a comma.
template <class Format>
void FormatNumbers(benchmark::State& st, Format format) {
  const std::vector<double> numbers = LoggedNumbers();
  std::vector<char> buf(25 * numbers.size() + kFormatShortestBufferSize);
  for (auto _ : st) {
    char* p = buf.data();
    for (double v : numbers) {
      p = format(p, v);
      *p++ = ',';
    }
    benchmark::DoNotOptimize(p);
    benchmark::ClobberMemory();
  }
  st.counters["per_number"] = PerNumber(numbers.size());
}
void BM_FormatShortest(benchmark::State& st) { FormatNumbers(st, FormatShortest); }
BENCHMARK(BM_FormatShortest)->Unit(benchmark::kMillisecond);
// The previous formatter, for comparison (same digits; fixed/exponent choice differs from fmt's).
void BM_ToChars(benchmark::State& st) {
  FormatNumbers(st, [](char* p, double v) { return std::to_chars(p, p + kFormatShortestBufferSize, v).ptr; });
}
BENCHMARK(BM_ToChars)->Unit(benchmark::kMillisecond);

// The same numbers a row of 42 at a time, as the CSV writer calls it.
void BM_FormatShortestList(benchmark::State& st) {
  const std::vector<double> numbers = LoggedNumbers();
  constexpr std::size_t kRow = 42;
  std::vector<char> buf(25 * numbers.size() + kFormatShortestBufferSize);
  for (auto _ : st) {
    char* p = buf.data();
    for (std::size_t i = 0; i + kRow <= numbers.size(); i += kRow) {
      p = FormatShortestList(p, numbers.data() + i, kRow, ',');
      *p++ = '\n';
    }
    benchmark::DoNotOptimize(p);
    benchmark::ClobberMemory();
  }
  st.counters["per_number"] = PerNumber(numbers.size());
}
BENCHMARK(BM_FormatShortestList)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mambosim

BENCHMARK_MAIN();
