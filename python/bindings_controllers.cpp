// The Python package's controller half (docs/plugins.md, "Python controllers"): controllers
// written in Python, registered as controller types of this process (`controller: {type: NAME,
// params: {...}}`) and flown by the C++ loop (py_controller.h), and the tools that fly them from
// Python: sweep shards merged, regress, tune.
#include "bindings_controllers.h"
#include "py_controller.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include <mambosim/control/registry.h>
#include <mambosim/io/atomic_file.h>
#include <mambosim/io/text_file.h>
#include <mambosim/sim/status.h>
#include <mambosim/sweep/baseline.h>
#include <mambosim/sweep/merge.h>
#include <mambosim/sweep/sweep.h>
#include <mambosim/tune/tune.h>

namespace mambosim {

namespace {

py::dict Objective(const ObjectiveValue& v) {
  py::dict d;
  d["objective"] = v.objective;
  d["statistic"] = v.statistic;
  d["mean_saturation"] = v.mean_saturation;
  d["runs"] = v.runs;
  d["completed"] = v.completed;
  return d;
}

// `mambosim regress PATHS [--update]` from Python: one dict per case.
py::list Regress(const std::vector<std::string>& paths, bool update, const std::vector<std::string>& search_dirs) {
  std::vector<BaselineCase> cases;
  for (const auto& f : FindBaselineFiles(paths)) cases.push_back(LoadBaseline(f));
  // A bad baseline is bad input, found before anything flies (ConfigError).
  for (const auto& c : cases) CheckBaselineCase(c, search_dirs);
  py::list out;
  for (const BaselineCase& c : cases) {
    RunOutcome outcome;
    {
      py::gil_scoped_release release;  // a Python controller takes it back at each step
      outcome = RunBaselineCase(c, search_dirs);
    }
    const CaseCheck check = CheckBaseline(c, outcome);
    py::dict d;
    d["file"] = c.file;
    d["name"] = c.name;
    d["status"] = outcome.status;
    d["message"] = outcome.message;
    d["pass"] = check.pass;
    py::list metrics;
    for (const MetricCheck& m : check.metrics) {
      py::dict e;
      e["metric"] = m.metric;
      e["baseline"] = m.baseline ? py::object(py::float_(*m.baseline)) : py::object(py::none());
      e["now"] = m.now;
      e["allowed"] = m.allowed;
      e["pass"] = m.pass;
      e["improved"] = m.improved;
      metrics.append(e);
    }
    d["metrics"] = metrics;
    d["updated"] = false;
    if (update && RanToEnd(outcome.status) && outcome.has_report) {
      const std::string before = ReadInputFile(c.file);
      const std::string text = UpdatedBaselineText(before, c, outcome.report);
      if (text != before) WriteFileAtomic(c.file, text, Durability::kSyncFileAndDirectory);
      d["updated"] = true;
    }
    out.append(d);
  }
  return out;
}

// `mambosim tune FILE --out OUT --jobs N [--resume]` from Python.
py::dict Tune(const std::string& path, const std::string& out, int jobs, bool resume,
              const std::vector<std::string>& search_dirs) {
  const TuneSpec spec = LoadTune(path, search_dirs);
  TuneOptions o;
  o.jobs = jobs;
  o.out_dir = !out.empty() ? out : "tunes/" + spec.name;
  o.resume = resume;
  o.progress = false;
  o.search_dirs = search_dirs;
  TuneOutcome r;
  {
    py::gil_scoped_release release;
    r = RunTune(spec, o);
  }
  py::list history;
  for (const TuneEvaluation& e : r.history) {
    py::dict d;
    d["index"] = e.index;
    d["values"] = e.values;
    d["value"] = Objective(e.value);
    d["replayed"] = e.replayed;
    history.append(d);
  }
  py::list names;
  for (const TuneParameter& p : spec.parameters) names.append(p.key);
  py::dict d;
  d["name"] = spec.name;
  d["out"] = o.out_dir;
  d["parameters"] = names;
  d["history"] = history;
  d["best"] = r.best;
  d["stop_reason"] = r.stop_reason;
  d["held_out_initial"] = Objective(r.held_out_initial);
  d["held_out_best"] = Objective(r.held_out_best);
  return d;
}

// A Python controller type: `controller: {type: NAME, params: {...}}` makes each run's controller
// with mambosim._controllers._make(NAME, model, control_period, params), the GIL taken. `params`:
// its numeric parameters with their defaults, in declaration order.
void RegisterPythonController(const std::string& name, const std::vector<std::pair<std::string, double>>& params) {
  ControllerParameters defaults;
  for (const auto& [k, v] : params) defaults.emplace(k, v);
  ControllerRegistration r;
  r.type = name;
  r.doc = "a Python controller (mambosim.register_controller)";
  r.defaults = defaults;
  r.visit = [params](Archive& a, std::any& p) {
    auto& values = std::any_cast<ControllerParameters&>(p);
    a.Section("params", [&](Archive& s) {
      for (const auto& [k, d] : params) {
        double& v = values.emplace(k, d).first->second;
        s.Number(k.c_str(), v, kAnyNumber, false);
      }
    }, false);
  };
  r.design = [name](const std::any& p, const ControllerContext& context) -> ControllerMaker {
    const ControllerParameters values = std::any_cast<const ControllerParameters&>(p);
    ControllerMaker make = [name, values, context]() -> std::unique_ptr<Controller> {
      py::gil_scoped_acquire gil;
      try {
        py::dict kwargs;
        for (const auto& [k, v] : values) kwargs[py::str(k)] = v;
        const py::object object = py::module_::import("mambosim._controllers")
                                      .attr("_make")(name, VehicleModelObject(context.model, context.sensors),
                                                     context.control_period, kwargs);
        return std::make_unique<PyController>(object, context.model);
      } catch (py::error_already_set& e) {
        throw std::invalid_argument("Python controller '" + name + "' could not be made:\n" + FormatPythonError(e));
      }
    };
    // A factory that raises is a configuration error, found at load; so is a controller on the raw
    // sensors in a scenario without them.
    CheckSensorInput(*make(), context);
    return make;
  };
  RegisterController(std::move(r));
}

}  // namespace

py::dict SweepOutcomeDict(const std::string& name, const SweepOutcome& r) {
  py::dict d;
  d["name"] = name;
  d["total"] = r.total;
  d["selected"] = r.selected;
  d["skipped"] = r.skipped;
  d["ran"] = r.ran;
  d["rows"] = r.rows;
  d["completed"] = r.completed;
  d["missing"] = r.missing;
  d["statuses"] = r.statuses;
  d["summary_path"] = r.summary_path;
  d["all_completed"] = r.AllCompleted();
  return d;
}

void BindControllers(py::module_& m, const std::vector<std::string>& search_dirs) {
  m.def("register_python_controller", [](const std::string& name,
                                         const std::vector<std::pair<std::string, double>>& params) {
    try {
      RegisterPythonController(name, params);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
  }, py::arg("name"), py::arg("params"));
  m.def("registered_controller_types", [] { return RegisteredControllerTypes(); });
  m.def("sweep_name", [search_dirs](const std::string& path) { return LoadSweep(path, search_dirs).name; },
        py::arg("path"));
  m.def("merge", [](const std::vector<std::string>& dirs, const std::string& out) {
    SweepOutcome r;
    {
      py::gil_scoped_release release;
      r = MergeSweeps(dirs, out);
    }
    return SweepOutcomeDict(std::filesystem::path(out).filename().string(), r);
  }, py::arg("dirs"), py::arg("out"));
  m.def("regress", [search_dirs](const std::vector<std::string>& paths, bool update) {
    return Regress(paths, update, search_dirs);
  }, py::arg("paths"), py::arg("update"));
  m.def("tune", [search_dirs](const std::string& path, const std::string& out, int jobs, bool resume) {
    return Tune(path, out, jobs, resume, search_dirs);
  }, py::arg("path"), py::arg("out"), py::arg("jobs"), py::arg("resume"));
}

}  // namespace mambosim
