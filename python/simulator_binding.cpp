// The stepping API of the Python package (docs/stepping.md): mambosim.Simulator, one vehicle
// stepped at the control rate at any command level, and VecSimulator, n vehicles stepped together
// on C++ threads with numpy arrays in and out, the GIL released while they fly.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <mambosim/scenario/config.h>
#include <mambosim/sim/simulator.h>
#include <mambosim/sim/vec_simulator.h>

namespace py = pybind11;

namespace mambosim {
namespace {

CommandLevel Level(const std::string& name) {
  if (const auto l = ParseCommandLevel(name)) return *l;
  std::string known;
  for (const char* n : CommandLevelNames()) known += (known.empty() ? "" : ", ") + std::string(n);
  throw py::value_error("level: expected one of " + known + ", got '" + name + "'");
}

py::array_t<double> Array(const double* data, py::ssize_t n) {
  py::array_t<double> a(n);
  std::copy(data, data + n, a.mutable_data());
  return a;
}

// One vehicle of a loaded scenario, stepped by the caller.
class PySimulator {
 public:
  PySimulator(std::shared_ptr<const Scenario> scenario, std::optional<std::uint64_t> seed, const std::string& level)
      : scenario_(std::move(scenario)), level_(Level(level)), x0_(InitialState()) {
    Build(seed);
  }

  py::dict Reset(std::optional<std::uint64_t> seed) {
    if (seed) Build(seed);
    {
      py::gil_scoped_release release;
      if (sim_->Reset(x0_)) sim_->Observe();
    }
    return Observation();
  }

  py::dict Step(py::array_t<double, py::array::c_style | py::array::forcecast> action) {
    if (action.size() != 4) throw py::value_error("action: expected 4 numbers at level " + std::string(ToString(level_)));
    if (sim_->done()) throw std::runtime_error("step: the run has ended (status " + ToString(sim_->result().status) +
                                               "); reset() starts another");
    const Command c{level_, Eigen::Map<const Vector4d>(action.data())};
    {
      py::gil_scoped_release release;
      if (sim_->Apply(c) && sim_->Advance()) sim_->Observe();
    }
    return Observation();
  }

  double control_period() const { return scenario_->config().sim.ts; }
  double duration() const { return scenario_->config().sim.duration; }
  const char* level() const { return ToString(level_); }

 private:
  State InitialState() const {
    return scenario_->initial_state();
  }
  void Build(std::optional<std::uint64_t> seed) {
    const SimOptions& o = scenario_->sim();
    sim_ = std::make_unique<Simulator>(scenario_->plant(), scenario_->model(), scenario_->reference(),
                                       seed ? Reseeded(o, *seed) : o, SampleOutput{false, {}});
  }
  py::dict Observation() {
    double obs[kObservationSize], state[kStateSize];
    WriteObservation(*sim_, obs);
    WriteState(sim_->state(), state);
    py::dict d;
    d["t"] = sim_->done() ? sim_->result().end_time : sim_->time();
    d["state"] = Array(state, kStateSize);
    d["estimate"] = Array(obs, 13);
    d["reference"] = Array(obs + 13, 10);
    d["motor_cmd"] = Array(sim_->sample().motor_cmd.data(), 4);
    d["done"] = sim_->done();
    d["status"] = sim_->done() ? ToString(sim_->result().status) : std::string("running");
    d["message"] = sim_->done() ? sim_->result().message : std::string();
    return d;
  }

  std::shared_ptr<const Scenario> scenario_;
  CommandLevel level_;
  State x0_;
  std::unique_ptr<Simulator> sim_;
};

class PyVecSimulator {
 public:
  PyVecSimulator(std::shared_ptr<const Scenario> scenario, std::size_t n, std::uint64_t seed, const std::string& level,
                 int threads, const std::string& integrator, std::optional<int> substeps)
      : scenario_(std::move(scenario)) {
    const Scenario& s = *scenario_;
    VecOptions vo;
    const auto kind = ParseVecIntegrator(integrator);
    if (!kind) throw py::value_error("integrator: expected one of cvode, rk4, got '" + integrator + "'");
    vo.integrator = *kind;
    vo.substeps = substeps.value_or(kDefaultRk4Substeps);
    vo.threads = threads;
    if (*kind == VecIntegrator::kCvode && substeps)
      throw py::value_error("substeps: only with integrator='rk4' (CVODE chooses its own steps)");
    vec_ = std::make_unique<VecSimulator>(n, s.plant(), s.model(), s.reference(), s.sim(), seed, s.initial_state(),
                                          Level(level), vo);
  }

  py::array_t<double> Reset() {
    py::array_t<double> obs({static_cast<py::ssize_t>(vec_->size()), static_cast<py::ssize_t>(kObservationSize)});
    double* o = obs.mutable_data();
    {
      py::gil_scoped_release release;
      vec_->Reset(o);
    }
    return obs;
  }

  py::tuple Step(py::array_t<double, py::array::c_style | py::array::forcecast> actions) {
    const auto n = static_cast<py::ssize_t>(vec_->size());
    if (actions.ndim() != 2 || actions.shape(0) != n || actions.shape(1) != 4)
      throw py::value_error("actions: expected shape (" + std::to_string(n) + ", 4)");
    py::array_t<double> obs({n, static_cast<py::ssize_t>(kObservationSize)}), reward(n);
    py::array_t<bool> terminated(n), truncated(n);
    const double* a = actions.data();
    double *o = obs.mutable_data(), *r = reward.mutable_data();
    bool *te = terminated.mutable_data(), *tr = truncated.mutable_data();
    {
      py::gil_scoped_release release;
      vec_->Step(a, o, r, te, tr);
    }
    return py::make_tuple(obs, reward, terminated, truncated);
  }

  py::array_t<double> States() const {
    py::array_t<double> out({static_cast<py::ssize_t>(vec_->size()), static_cast<py::ssize_t>(kStateSize)});
    vec_->States(out.mutable_data());
    return out;
  }
  std::size_t size() const { return vec_->size(); }
  const char* integrator() const { return ToString(vec_->integrator()); }

 private:
  std::shared_ptr<const Scenario> scenario_;
  std::unique_ptr<VecSimulator> vec_;
};

}  // namespace

void BindSimulator(py::module_& m) {
  py::class_<PySimulator>(m, "Simulator")
      .def(py::init([](const Scenario& s, std::optional<std::uint64_t> seed, const std::string& level) {
             return PySimulator(std::make_shared<const Scenario>(s), seed, level);
           }),
           py::arg("scenario"), py::arg("seed") = py::none(), py::arg("level") = "wrench")
      .def("reset", &PySimulator::Reset, py::arg("seed") = py::none())
      .def("step", &PySimulator::Step, py::arg("action"))
      .def_property_readonly("control_period", &PySimulator::control_period)
      .def_property_readonly("duration", &PySimulator::duration)
      .def_property_readonly("level", &PySimulator::level);
  py::class_<PyVecSimulator>(m, "VecSimulator")
      .def(py::init([](const Scenario& s, std::size_t n, std::uint64_t seed, const std::string& level, int threads,
                       const std::string& integrator, std::optional<int> substeps) {
             return std::make_unique<PyVecSimulator>(std::make_shared<const Scenario>(s), n, seed, level, threads,
                                                     integrator, substeps);
           }),
           py::arg("scenario"), py::arg("n"), py::arg("seed") = 0, py::arg("level") = "wrench", py::arg("threads") = 0,
           py::arg("integrator") = "cvode", py::arg("substeps") = py::none())
      .def_property_readonly("integrator", &PyVecSimulator::integrator)
      .def("reset", &PyVecSimulator::Reset)
      .def("step", &PyVecSimulator::Step, py::arg("actions"))
      .def("states", &PyVecSimulator::States)
      .def("__len__", &PyVecSimulator::size);
  m.attr("OBSERVATION_SIZE") = kObservationSize;
  m.attr("STATE_SIZE") = kStateSize;
  m.attr("COMMAND_LEVELS") = py::cast(std::vector<std::string>(CommandLevelNames().begin(), CommandLevelNames().end()));
}

}  // namespace mambosim
