// tune: parameters chosen by a derivative-free optimiser over the statistics of sweeps (lib/mambosim/tune).

#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include <mambosim/io/number_format.h>
#include <mambosim/tune/tune.h>

namespace mambosim::app {
namespace {
namespace fs = std::filesystem;

std::string Num(double v) { return FormatShortestString(v); }

}  // namespace

void AddTuneCommands(CLI::App& app) {
  struct TuneArgs {
    std::string file, out;
    int jobs = 0;
    bool resume = false, quiet = false;
  };
  auto ta = std::make_shared<TuneArgs>();
  CLI::App* tune = app.add_subcommand("tune", "Tune parameters with an NLopt optimiser over the statistics of a sweep's runs");
  tune->add_option("tune", ta->file, "Tune YAML file (docs/sweeps.md: Tuning)")->required();
  tune->add_option("--jobs,-j", ta->jobs, "Parallel runs of each evaluation (default: all cores); results do not depend on it")
      ->check(CLI::Range(0, kMaxJobs));
  tune->add_option("--out", ta->out, "Output directory (default tunes/<name>)")->check(kNonEmpty);
  tune->add_flag("--resume", ta->resume, "Continue the tune in --out: replay the evaluations in its history.csv");
  tune->add_flag("--quiet", ta->quiet, "No progress on stderr, no summary on stdout");
  tune->footer(
      "Writes DIR/history.csv (one row per evaluation, rewritten durably after each), DIR/evals/NNNN/ (each\n"
      "evaluation's sweep), DIR/best.yaml (the best parameters as overrides), DIR/held_out_initial/ and\n"
      "DIR/held_out_best/ (sweeps of the initial and best values on held-out samples) and DIR/tune.json.\n"
      "Exit codes: 0 the best values are no worse than the initial ones on the held-out samples; 1 they\n"
      "are worse there (the tune over-fitted its samples); 2 bad tune file, bad option or DIR holds another\n"
      "tune; 4 I/O error; 130/143 interrupted (--resume continues).");
  tune->callback([ta] {
    const TuneSpec spec = LoadTune(ta->file, SearchDirs());
    TuneOptions o;
    o.jobs = ta->jobs;
    o.resume = ta->resume;
    o.progress = !ta->quiet;
    o.search_dirs = SearchDirs();
    o.cancel = &Interrupts();
    o.out_dir = !ta->out.empty() ? ta->out : (fs::path("tunes") / spec.name).string();
    const TuneOutcome r = RunTune(spec, o);
    const TuneEvaluation& best = r.history[r.best];
    const TuneEvaluation& initial = r.history.front();
    if (!ta->quiet) {
      PrintOutput("{}: {} evaluations ({}); best: evaluation {}\n", spec.name, r.history.size(), r.stop_reason, best.index);
      for (std::size_t i = 0; i < spec.parameters.size(); ++i)
        PrintOutput("  {} = {}  (initial {})\n", spec.parameters[i].key, Num(best.values[i]), Num(initial.values[i]));
      PrintOutput("  objective on the tuning samples: {} (initial {})\n", Num(best.value.objective), Num(initial.value.objective));
      PrintOutput("  objective on {} held-out samples (seed {}): {} ({}/{} completed; initial {}, {}/{} completed)\n",
                 spec.held_out_samples, spec.held_out_seed, Num(r.held_out_best.objective), r.held_out_best.completed,
                 r.held_out_best.runs, Num(r.held_out_initial.objective), r.held_out_initial.completed,
                 r.held_out_initial.runs);
      PrintOutput("  best: {}\n", (fs::path(o.out_dir) / "best.yaml").string());
    }
    ExitCode() = r.held_out_best.objective <= r.held_out_initial.objective ? kExitOk : kExitRunFailed;
  });
}

}  // namespace mambosim::app
