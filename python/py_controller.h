#pragma once
// A Python object as a mambosim Controller (docs/plugins.md, "Python controllers"): the engine's
// loop calls its step(t, estimate, reference) at the control rate, with read-only NumPy views of
// the estimate and the reference refilled in place before each call (no per-call copies of
// objects), and its optional reset() and allocated(allocation). A whole flight code on the raw
// sensors (class attribute inputs = "sensors") gets step(t, estimate, reference, sensors), the
// readings as read-only views of the same kind.
#include <memory>
#include <optional>
#include <string>

#include <pybind11/pybind11.h>

#include <mambosim/control/controller.h>

namespace mambosim {

namespace py = pybind11;

/// A controller written in Python. Every call takes the GIL (a sweep's or a run's C++ thread) or
/// finds it held (a run stepped from Python). Anything the Python side raises or returns wrongly
/// becomes the step's std::runtime_error (the run ends controller_failed with it, traceback and
/// all); nothing crosses into the engine as a Python error.
class PyController final : public Controller {
 public:
  /// `object` has step(t, estimate, reference) returning 4 numbers at its level: its attribute
  /// `command_level` (a name of control/command.h: "wrench" if absent). With its attribute
  /// `inputs` "sensors" (default "estimate") it reads the raw sensors: step(t, estimate, reference,
  /// sensors). Needs the GIL.
  PyController(py::object object, const VehicleParams& model);
  ~PyController() override;
  PyController(const PyController&) = delete;
  PyController& operator=(const PyController&) = delete;

  Wrench Step(double t, const State& x, const FlatOutput& ref) override;
  CommandLevel level() const override { return level_; }
  Command StepCommand(double t, const State& x, const FlatReference& ref) override;
  void Allocated(const Allocation& allocation) override;
  bool reads_sensors() const override { return sensors_; }
  void ReadSensors(const SensorReadings& readings) override;
  const VehicleParams& model() const override { return model_; }
  void Reset() override;
  std::string Name() const override { return name_; }

 private:
  struct Views;
  Vector4d Call(double t, const State& x, const FlatOutput& ref);
  void FillSensors(const SensorReadings& r);  // into the views' buffer, the GIL held

  VehicleParams model_;
  CommandLevel level_ = CommandLevel::kWrench;
  bool sensors_ = false;  // inputs = "sensors"
  const SensorReadings* readings_ = nullptr;  // ReadSensors' readings, valid until the step returns
  std::string name_;
  std::unique_ptr<Views> views_;  // Python objects: touched only with the GIL held
  std::string pending_error_;     // what reset() or allocated() raised, reported by the next step
};

/// The Python exception being handled as text: its traceback and message, as Python prints it.
std::string FormatPythonError(py::error_already_set& e);

/// The vehicle as the Python object mambosim.VehicleModel (mass, inertia, gravity, ...), with
/// `sensors` (mambosim.SensorSuite: rates, mounts, the floor) when the scenario has onboard sensors,
/// else None.
py::object VehicleModelObject(const VehicleParams& v, const std::optional<SensorSuiteInfo>& sensors = std::nullopt);

}  // namespace mambosim
