// bench: wall time, real-time factor and CVODE work per simulated second of whole runs, with the
// cost of writing the outputs reported separately. Numbers to read, never to assert on.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include <mambosim/scenario/output.h>

namespace mambosim::app {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

struct Stats {
  double median = 0.0, min = 0.0, max = 0.0;  // s
};
Stats Summarize(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v.front(), v.back()};
}

struct BenchResult {
  std::string scenario, controller, status, message;
  int repeats = 0;
  double simulated_time = 0.0;  // s
  Stats load, simulate, write, streamed;  // s
  long steps = 0, rhs_evals = 0;
  std::uintmax_t timeseries_bytes = 0;
};

BenchResult BenchOne(const std::string& scenario, const LoadOptions& lo, int repeats, int warmup,
                     const fs::path& tmp) {
  BenchResult b;
  std::vector<double> load, sim, write;
  std::optional<Scenario> loaded;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    loaded.emplace(LoadScenario(scenario, lo));
    load.push_back(Seconds(t0, Clock::now()));
  }
  const ScenarioConfig& config = loaded->config();
  b.scenario = config.name;
  b.controller = config.controller.name;
  b.repeats = repeats;
  for (int i = 0; i < warmup; ++i) RunScenario(*loaded, {}, nullptr, &Interrupts());
  const fs::path out = tmp / fmt::format("{}-{}", config.name, config.controller.name);
  for (int i = 0; i < repeats; ++i) {
    const RunResult r = RunScenario(*loaded, {}, nullptr, &Interrupts());
    sim.push_back(r.report.wall_time);
    const auto t0 = Clock::now();
    WriteRunOutputs(out.string(), config, r);
    write.push_back(Seconds(t0, Clock::now()));
    b.status = ToString(r.report.status);
    b.message = r.report.message;
    b.simulated_time = r.report.simulated_time;
    b.steps = r.report.cvode.steps;
    b.rhs_evals = r.report.cvode.rhs_evals;
  }
  b.timeseries_bytes = fs::file_size(out / TimeseriesFileName(config.output.format));
  // What `mambosim run` does once the configuration is loaded: fly while streaming the CSV, then
  // write the other files (RunToDirectory).
  std::vector<double> streamed;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    RunToDirectory(out.string(), *loaded, true, &Interrupts());
    streamed.push_back(Seconds(t0, Clock::now()));
  }
  b.streamed = Summarize(streamed);
  b.load = Summarize(load);
  b.simulate = Summarize(sim);
  b.write = Summarize(write);
  return b;
}

nlohmann::ordered_json ToJson(const BenchResult& b) {
  auto stats = [](const Stats& s) {
    return nlohmann::ordered_json{{"median", s.median}, {"min", s.min}, {"max", s.max}};
  };
  const double sim_s = std::max(b.simulated_time, 1e-300);
  return {{"scenario", b.scenario},
          {"controller", b.controller},
          {"status", b.status},
          {"message", b.message},
          {"repeats", b.repeats},
          {"simulated_time_s", b.simulated_time},
          {"simulate_wall_s", stats(b.simulate)},
          {"real_time_factor", b.simulated_time / b.simulate.median},
          {"write_outputs_wall_s", stats(b.write)},
          {"load_config_wall_s", stats(b.load)},
          {"run_streamed_wall_s", stats(b.streamed)},
          {"timeseries_bytes", b.timeseries_bytes},
          {"cvode_steps", b.steps},
          {"cvode_rhs_evals", b.rhs_evals},
          {"cvode_steps_per_simulated_s", static_cast<double>(b.steps) / sim_s},
          {"cvode_rhs_evals_per_simulated_s", static_cast<double>(b.rhs_evals) / sim_s}};
}

void PrintText(const BenchResult& b, int warmup) {
  auto ms = [](double s) { return 1e3 * s; };
  PrintOutput("{} / {}: {:g} s simulated, {}, {} repeats after {} warm-up\n", b.scenario, b.controller,
             b.simulated_time, b.status, b.repeats, warmup);
  PrintOutput("  simulate       median {:8.2f} ms  min {:8.2f}  max {:8.2f}   real-time factor {:.0f}x\n",
             ms(b.simulate.median), ms(b.simulate.min), ms(b.simulate.max), b.simulated_time / b.simulate.median);
  PrintOutput("  write outputs  median {:8.2f} ms  min {:8.2f}  max {:8.2f}   (timeseries.csv {:.2f} MB + metrics.json"
             " + resolved.yaml)\n",
             ms(b.write.median), ms(b.write.min), ms(b.write.max), static_cast<double>(b.timeseries_bytes) / 1e6);
  PrintOutput("  load config    median {:8.2f} ms  min {:8.2f}  max {:8.2f}\n", ms(b.load.median), ms(b.load.min),
             ms(b.load.max));
  PrintOutput("  run, streamed  median {:8.2f} ms  min {:8.2f}  max {:8.2f}   real-time factor {:.0f}x (as `mambosim run`"
             " after loading)\n",
             ms(b.streamed.median), ms(b.streamed.min), ms(b.streamed.max), b.simulated_time / b.streamed.median);
  const double sim_s = std::max(b.simulated_time, 1e-300);
  PrintOutput("  CVODE          {:.0f} steps, {:.0f} RHS evaluations per simulated second ({} steps, {} RHS in total)\n",
             static_cast<double>(b.steps) / sim_s, static_cast<double>(b.rhs_evals) / sim_s, b.steps, b.rhs_evals);
}

}  // namespace

void AddBenchCommands(CLI::App& app) {
  struct BenchArgs {
    CommonOptions common;
    std::vector<std::string> scenarios;
    int repeats = 5;
    int warmup = 1;
    bool json = false;
  };
  auto a = std::make_shared<BenchArgs>();
  CLI::App* bench = app.add_subcommand("bench", "Time whole runs: wall time, real-time factor, CVODE work, output cost");
  bench->add_option("scenarios", a->scenarios,
                    "Scenario YAML files (default: scenarios/paper_lemniscate.yaml with every shipped controller)");
  bench->add_option("--repeats,-n", a->repeats, "Timed runs per scenario (median, min, max)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  bench->add_option("--warmup", a->warmup, "Untimed runs first")->check(CLI::Range(0, 10000))->capture_default_str();
  AddCommonOptions(bench, a->common);
  bench->add_flag("--json", a->json, "Print JSON (an array, one object per scenario and controller)");
  bench->footer(
      "simulate: the engine only (RunScenario's wall time, no file output); write outputs: timeseries.csv,\n"
      "metrics.json and resolved.yaml to a temporary directory; load config: parsing and validation;\n"
      "run, streamed: what `mambosim run` does after loading (fly while streaming timeseries.csv, then\n"
      "write the other files). Process start-up is not included: time whole commands with hyperfine.\n"
      "Exit codes: 0 all runs completed; 1 a run did not complete; 2 bad input.");
  bench->callback([a] {
    struct Case {
      std::string scenario;
      LoadOptions options;
    };
    std::vector<Case> cases;
    const LoadOptions base = MakeLoadOptions(a->common);
    if (a->scenarios.empty()) {
      const std::string data = MAMBOSIM_DATA_DIR;
      std::vector<std::string> controllers{a->common.controller};
      if (a->common.controller.empty()) {
        controllers = {"pid"};
        if (fs::exists(fs::path(data) / "configs/controllers/tgelqr.yaml")) controllers.push_back("tgelqr");
      }
      for (const auto& c : controllers) {
        LoadOptions lo = base;
        lo.controller = c;
        cases.push_back({(fs::path(data) / "scenarios/paper_lemniscate.yaml").string(), lo});
      }
    } else {
      for (const auto& s : a->scenarios) cases.push_back({s, base});
    }
    const fs::path tmp = fs::temp_directory_path() / fmt::format("mambosim-bench-{}", ::getpid());
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    bool ok = true;
    try {
      for (const auto& c : cases) {
        const BenchResult b = BenchOne(c.scenario, c.options, a->repeats, a->warmup, tmp);
        ok = ok && (b.status == "completed" || b.status == "landed");
        if (a->json) all.push_back(ToJson(b));
        else PrintText(b, a->warmup);
      }
    } catch (...) {
      fs::remove_all(tmp);
      throw;
    }
    fs::remove_all(tmp);
    if (a->json) PrintOutput("{}\n", all.dump(2));
    ExitCode() = ok ? kExitOk : kExitRunFailed;
  });
}

}  // namespace mambosim::app
