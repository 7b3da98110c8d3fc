#pragma once
/// The one interface every flight controller implements (docs/contributing.md: "one small interface where
/// there really are alternatives").

#include <memory>
#include <string>

#include <mambosim/control/command.h>
#include <mambosim/control/flatness.h>
#include <mambosim/model/allocator.h>
#include <mambosim/model/sensor_readings.h>
#include <mambosim/model/vehicle.h>
#include <mambosim/trajectory/reference.h>

namespace mambosim {

/// A discrete-time controller stepped at a fixed period Ts. It owns its integrator state.
///
/// A controller commands a wrench (thrust along −z_B and body torque, model/vehicle.h's Wrench),
/// as PX4's attitude control does; it knows no mixer. The engine's Allocator mixes the wrench with
/// the controller's model() (the flight software's view of the rotors), clamps the commands to the
/// hardware's range, holds them over the period, and reports what it made of them to Allocated()
/// (docs/design.md §3, §5; docs/contributing.md, "Adding a controller").
class Controller {
 public:
  virtual ~Controller() = default;
  /// One control step at time t from the (measured) state and the reference's flat outputs at t.
  virtual Wrench Step(double t, const State& x, const FlatOutput& ref) = 0;
  /// The same step for a caller that holds the reference's unit-mass flat state as well (the
  /// engine makes it once per control instant): a controller that needs the flat state takes it
  /// from `ref` when it was made for the controller's own gravity and attitude mode, instead of
  /// computing it again. Returns what Step(t, x, ref.flat) returns, bit for bit.
  virtual Wrench StepWithFlatState(double t, const State& x, const FlatReference& ref) {
    return Step(t, x, ref.flat);
  }
  /// The level this controller commands at (control/command.h): kWrench, Step's wrench, unless
  /// it says otherwise; the engine flies a higher level through the FCS's inner loops and a
  /// lower one past the mixer.
  virtual CommandLevel level() const { return CommandLevel::kWrench; }
  /// One step at level(): by default Step's wrench. A controller of another level overrides this
  /// (and gives Step the wrench its command makes, or throws if it has none).
  virtual Command StepCommand(double t, const State& x, const FlatReference& ref) {
    return WrenchCommand(StepWithFlatState(t, x, ref));
  }
  /// What the allocator made of the wrench the last Step returned (the motor commands and whether
  /// they saturated), before the next Step: the input of an anti-windup that needs to know. The
  /// default ignores it.
  virtual void Allocated(const Allocation& /*allocation*/) {}
  /// Whether this controller reads the raw sensor readings itself (a whole flight code: its own
  /// estimator and controller). The engine then calls ReadSensors before every step with the
  /// readings the onboard estimator received at that instant; the estimate Step is given is still
  /// the built-in estimator's (to pass on, compare or log). Such a controller needs an onboard
  /// estimator in the loop (a scenario with `estimator.type: truth` is refused at load).
  virtual bool reads_sensors() const { return false; }
  /// The readings the onboard estimator received at this control instant (sense/sensors.h: the
  /// latest reading of every sensor, with valid and fresh flags), before the step at that instant.
  /// Called only when reads_sensors(); valid until the step returns.
  virtual void ReadSensors(const SensorReadings& /*readings*/) {}
  /// The vehicle this controller believes it flies (mass, inertia, rotor geometry and maps): the
  /// allocator mixes its wrench with this model, never with the plant's true coefficients.
  virtual const VehicleParams& model() const = 0;
  /// Clear all internal state (integrators, memories) as at construction.
  virtual void Reset() = 0;
  /// "pid", "tgelqr", ...
  virtual std::string Name() const = 0;
};

}  // namespace mambosim
