// The C++ half of the Python package `mambosim` (python/mambosim/__init__.py is the other half):
// load and validate scenarios, fly them, run sweeps, with the same library calls as the CLI's
// `run`, `validate` and `sweep`, so every number is the CLI's.
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <future>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <mambosim/scenario/config.h>
#include <mambosim/scenario/output.h>
#include <mambosim/io/io_error.h>
#include <mambosim/io/text_file.h>
#include <mambosim/sim/status.h>
#include <mambosim/sim/timeseries.h>
#include <mambosim/sweep/runner.h>
#include <mambosim/sweep/sweep.h>

#include "bindings_controllers.h"

namespace py = pybind11;

namespace mambosim {
namespace {

// Where `controller="NAME"` is looked for after the scenario's folder and its parent: the current
// directory, then the source tree, as for the CLI (apps/mambosim: SearchDirs).
std::vector<std::string> SearchDirs() { return {std::filesystem::current_path().string(), MAMBOSIM_DATA_DIR}; }

Scenario Load(const std::string& path, const std::string& controller, const std::vector<std::string>& overrides) {
  LoadOptions o;
  o.controller = controller;
  o.overrides = overrides;
  o.search_dirs = SearchDirs();
  // Loading builds the reference (a waypoint plan's QP) and the controller (a CARE): C++ only, so
  // other Python threads run meanwhile.
  py::gil_scoped_release release;
  return LoadScenario(path, o);
}

// Runs `work(token)` (C++ only: it must not touch Python objects) with the GIL released, and
// stops it on Ctrl-C as the CLI's SIGINT does. Python's own SIGINT handler only records the
// signal; its KeyboardInterrupt is raised when the main thread next runs Python code, which a
// long run or sweep would reach only at its end. So on the main thread the work goes to a thread
// of its own while this one checks for signals (PyErr_CheckSignals) every kSignalPoll: on an
// exception there (KeyboardInterrupt, or whatever a Python handler raised) this call's own
// cancellation token is cancelled, the work waited for (a sweep syncs its journal and stays
// resumable; a run removes its temporaries) and the exception raised. Other threads' runs, with
// tokens of their own, fly on.
template <typename Work>
auto Interruptible(Work work) -> decltype(work(std::declval<const CancellationToken*>())) {
  using Result = decltype(work(std::declval<const CancellationToken*>()));
  CancellationToken token;
  const py::object threading = py::module_::import("threading");
  if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) {
    py::gil_scoped_release release;  // no signal is handled on this thread: run it here
    return work(&token);
  }
  constexpr auto kSignalPoll = std::chrono::milliseconds(50);
  std::packaged_task<Result()> task([&work, &token] { return work(&token); });
  std::future<Result> done = task.get_future();
  std::thread worker;
  {
    py::gil_scoped_release release;
    worker = std::thread(std::move(task));
  }
  for (;;) {
    bool finished = false;
    {
      py::gil_scoped_release release;
      finished = done.wait_for(kSignalPoll) == std::future_status::ready;
    }
    if (finished) break;
    if (PyErr_CheckSignals() != 0) {
      {
        py::gil_scoped_release release;
        token.cancel(SIGINT);  // the run's next control step, a sweep's next run, stops
        worker.join();
      }
      try {
        done.get();  // the work's own end (Interrupted, or it had just finished): superseded
      } catch (...) {
      }
      throw py::error_already_set();
    }
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  return done.get();
}

// timeseries.csv text → one NumPy array per column, in header order. The CSV holds every number
// in shortest round-trip form, so std::from_chars gives back exactly the doubles that were written.
py::dict ParseTimeseries(const std::string& csv) {
  const std::size_t header_end = csv.find('\n');
  if (header_end == std::string::npos) throw std::runtime_error("timeseries.csv: no header line");
  std::vector<std::string> names;
  for (std::size_t b = 0; b <= header_end;) {
    const std::size_t e = std::min(csv.find(',', b), header_end);
    names.push_back(csv.substr(b, e - b));
    b = e + 1;
  }
  std::vector<std::vector<double>> columns(names.size());
  const char* p = csv.data() + header_end + 1;
  const char* const end = csv.data() + csv.size();
  while (p < end) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      double v = 0.0;
      const auto r = std::from_chars(p, end, v);
      const char want = c + 1 < names.size() ? ',' : '\n';
      if (r.ec != std::errc() || r.ptr == end || *r.ptr != want)
        throw std::runtime_error("timeseries.csv: malformed row (column " + names[c] + ")");
      columns[c].push_back(v);
      p = r.ptr + 1;
    }
  }
  py::dict out;
  for (std::size_t c = 0; c < names.size(); ++c) {
    py::array_t<double> a(static_cast<py::ssize_t>(columns[c].size()));
    std::copy(columns[c].begin(), columns[c].end(), a.mutable_data());
    out[py::str(names[c])] = a;
  }
  return out;
}

// Flies `config`. With `out` non-empty, exactly what `mambosim run --out OUT` does (the same
// files; with output.format: npy the time series is left for the caller to read from
// timeseries.npy); otherwise the same run, its timeseries.csv formatted in memory.
py::dict Run(const Scenario& scenario, const std::string& out) {
  const ScenarioConfig& config = scenario.config();
  std::string csv, metrics_json;
  RunStatus status;
  std::string message;
  Interruptible([&](const CancellationToken* cancel) {
    if (!out.empty()) {
      const RunResult r = RunToDirectory(out, scenario, true, cancel);
      // An npy run's doubles are read back from its timeseries.npy by the Python side.
      if (config.output.format == TimeseriesFormat::kCsv) csv = ReadInputFile(out + "/timeseries.csv");
      metrics_json = MetricsJson(r.report);
      status = r.report.status;
      message = r.report.message;
    } else {
      TimeseriesFormatter csv_formatter(config.output.decimation,
                                        [&csv](const char* data, std::size_t size) { csv.append(data, size); },
                                        TimeseriesFormat::kCsv, OutputColumns(config));
      SampleOutput sample_output;
      sample_output.keep_log = false;
      sample_output.sink = [&csv_formatter](const Sample& s) { csv_formatter.Add(s); };
      const RunResult r = RunScenario(scenario, sample_output, nullptr, cancel);
      csv_formatter.Finish();
      metrics_json = MetricsJson(r.report);
      status = r.report.status;
      message = r.report.message;
    }
  });
  py::dict d;
  d["status"] = ToString(status);
  d["message"] = message;
  d["metrics_json"] = metrics_json;
  d["resolved_yaml"] = ResolvedYaml(config);
  if (csv.empty())
    d["timeseries"] = py::none();  // output.format: npy with `out`: timeseries.npy holds them
  else
    d["timeseries"] = ParseTimeseries(csv);
  return d;
}

py::dict Sweep(const std::string& path, const std::string& out, int jobs, const std::string& shard, bool resume,
               bool save_runs, bool progress, const std::string& controller_section) {
  SweepSpec spec = LoadSweep(path, SearchDirs());
  // A controller for every run (a Python controller's section, mambosim.sweep(controller=)): the
  // first fixed override, so the sweep's own controller.* overrides and grid keys apply on it.
  if (!controller_section.empty()) {
    for (const GridBlock& b : spec.grid)
      for (const GridParameter& p : b.parameters)
        if (p.key == "controller")
          throw ConfigError(path, p.line, "grid.controller",
                            "the sweep varies the controller: a controller= for every run cannot replace it");
    spec.overrides.insert(spec.overrides.begin(), std::make_pair(std::string("controller"), controller_section));
    spec.override_lines.insert(spec.override_lines.begin(), 0);
  }
  SweepOptions o;
  o.jobs = jobs;
  if (!shard.empty()) o.shard = ParseShard(shard);
  // The CLI's default directory (apps/mambosim/cmd_sweep.cpp).
  o.out_dir = !out.empty()          ? out
              : o.shard.count > 1 ? "sweeps/" + spec.name + "-shard-" + std::to_string(o.shard.index) + "-of-" +
                                        std::to_string(o.shard.count)
                                  : "sweeps/" + spec.name;
  o.resume = resume;
  o.save_runs = save_runs;
  o.progress = progress;
  o.search_dirs = SearchDirs();
  const SweepOutcome r = Interruptible([&](const CancellationToken* cancel) {
    o.cancel = cancel;
    return RunSweep(spec, o);
  });
  return SweepOutcomeDict(spec.name, r);
}

}  // namespace

void BindSimulator(py::module_& m);  // simulator_binding.cpp
}  // namespace mambosim

PYBIND11_MODULE(_mambosim, m) {
  using namespace mambosim;
  m.doc() = "mambosim's C++ library; use the `mambosim` package, not this module.";

  // pybind11 looks NumPy's C API up on the first py::array_t, in a function-local static
  // (npy_api::get) whose initialisation imports numpy. Left to the first run, two threads' first
  // calls deadlock: one holds the static's initialisation guard while the import waits for the
  // GIL, the other holds the GIL while it waits at the guard. Done here, under the import lock,
  // the static is initialised before any thread can call in.
  py::array_t<double> numpy_api_initialised(0);
  static_cast<void>(numpy_api_initialised);

  // ConfigError → mambosim.ConfigError(message, file, line, key), defined in __init__.py.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      const py::object type = py::module_::import("mambosim").attr("ConfigError");
      const py::object error = type(e.what(), e.file(), e.line(), e.key());
      PyErr_SetObject(type.ptr(), error.ptr());
    } catch (const Interrupted& e) {
      // Work stopped by its cancellation token (Interruptible, on a Ctrl-C).
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });

  // A loaded scenario, built once: `run` flies it as often as asked without loading it again.
  py::class_<Scenario>(m, "Scenario")
      .def_property_readonly("name", [](const Scenario& s) { return s.config().name; })
      .def_property_readonly("source_file", [](const Scenario& s) { return s.config().source_file; })
      .def_property_readonly("controller", [](const Scenario& s) { return s.config().controller.name; })
      .def_property_readonly("vehicle", [](const Scenario& s) { return s.config().vehicle.name; })
      .def_property_readonly("duration", [](const Scenario& s) { return s.config().sim.duration; })
      .def_property_readonly("control_period", [](const Scenario& s) { return s.config().sim.ts; })
      .def("resolved_yaml", [](const Scenario& s) { return ResolvedYaml(s.config()); });

  m.def("load", &Load, py::arg("path"), py::arg("controller"), py::arg("overrides"));
  m.def("run", &Run, py::arg("config"), py::arg("out"));
  m.def("sweep", &Sweep, py::arg("path"), py::arg("out"), py::arg("jobs"), py::arg("shard"), py::arg("resume"),
        py::arg("save_runs"), py::arg("progress"), py::arg("controller_section") = "");
  // The one "ran to its end" rule (sim/status.h): for a status name read from any output.
  m.def("ran_to_end", [](const std::string& status) { return RanToEnd(std::string_view(status)); },
        py::arg("status"));
  BindControllers(m, SearchDirs());
  // The base columns; switched-on effects append theirs (wind_x, ...).
  m.def("timeseries_columns", [] { return TimeseriesColumns(); });
  BindSimulator(m);
  // The column table (sim/timeseries.h): each field's columns, unit, meaning and group.
  m.def("timeseries_fields", [] {
    py::list fields;
    for (const TimeseriesField& f : TimeseriesFields()) {
      py::dict d;
      d["columns"] = std::vector<std::string>(f.names.begin(), f.names.begin() + f.width);
      d["unit"] = f.unit;
      d["meaning"] = f.meaning;
      d["group"] = f.group == ColumnGroup::kBase ? "base" : f.group == ColumnGroup::kWind ? "wind" : "estimation";
      fields.append(d);
    }
    return fields;
  });
}
