#pragma once
/// Closed-loop engine: a discrete controller at Ts whose wrench the engine's allocator turns into
/// motor commands, zero-order hold on them, the plant integrated by CVODE exactly to each control
/// instant (docs/design.md §3).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <mambosim/control/controller.h>
#include <mambosim/control/flatness.h>
#include <mambosim/control/pid.h>
#include <mambosim/integrate/cvode_integrator.h>
#include <mambosim/model/aerodynamics.h>
#include <mambosim/model/ground.h>
#include <mambosim/model/vehicle.h>
#include <mambosim/model/wind.h>
#include <mambosim/sense/estimator.h>
#include <mambosim/sense/sensors.h>
#include <mambosim/sense/truth.h>
#include <mambosim/sim/options.h>
#include <mambosim/sim/sample.h>
#include <mambosim/sim/status.h>
#include <mambosim/sim/termination.h>
#include <mambosim/trajectory/reference.h>

namespace mambosim {

struct SimResult {
  RunStatus status = RunStatus::kCompleted;
  std::string message;        // why the run ended early
  double end_time = 0.0;      // s, last logged instant
  std::vector<Sample> log;    // one sample per control instant t_k = k Ts, k = 0..N (if kept)
  CvodeStats cvode;
};

/// The onboard sensors a controller that reads them is told of (ControllerContext::sensors): none
/// with estimator.type truth, else the suite's rates and mounts and the estimator's floor.
std::optional<SensorSuiteInfo> OnboardSensors(const SimOptions& options);

/// Initial state on the reference at time t: the full flat state, rotors spinning at the speeds
/// that produce the reference thrust and torque (τ = J ẇ + w × J w).
State InitialStateOnReference(const VehicleParams& plant, const Reference& ref, double t,
                              AttitudeMode mode = AttitudeMode::kHeading);

/// Integrator state layout: p(3) v(3) q(4: w x y z) w(3) [rotor speeds(4) when τ_m > 0].
namespace layout {
inline constexpr int kP = 0, kV = 3, kQ = 6, kW = 10, kRotor = 13;
inline constexpr int kRigidSize = 13, kFullSize = 17;
}  // namespace layout
Eigen::VectorXd PackState(const State& x, bool with_rotors);
State UnpackState(const double* y, bool with_rotors);
/// Write a derivative in the same layout.
void PackDerivative(const StateDerivative& d, bool with_rotors, double* ydot);

/// Where a run's samples go: kept in SimResult::log, handed to `sink` as they are made (in time
/// order, the same samples the log would hold), or both. Streaming them (the CSV writer, metrics)
/// instead of keeping a 25 s log saves 2 MB of fresh memory per run.
struct SampleOutput {
  bool keep_log = true;
  std::function<void(const Sample&)> sink;
};

/// A reference sampled at the control instants t_k = k·ts, k = 0..n, each with its unit-mass
/// flat state (EvaluateFlatReference under `gravity` in `mode`): what every run of a sweep over
/// the same reference computes at every step, computed once and shared by the runs (immutable,
/// so thread-safe). About 300 bytes a sample: 1.5 MB for a 25 s run at 200 Hz.
class ReferenceSamples {
 public:
  ReferenceSamples(const Reference& ref, double ts, long n, double gravity, AttitudeMode mode);
  /// Whether these are the samples a run with this control period, number of periods, gravity
  /// and logged attitude mode asks for at every step.
  bool Covers(double ts, long n, double gravity, AttitudeMode mode) const {
    return ts == ts_ && n <= last_ && gravity == gravity_ && mode == mode_;
  }
  /// The sample at t_k = k·ts, 0 ≤ k ≤ n.
  const FlatReference& at(long k) const { return samples_[static_cast<std::size_t>(k)]; }
  std::size_t bytes() const { return samples_.size() * sizeof(FlatReference); }

 private:
  double ts_, gravity_;
  long last_;
  AttitudeMode mode_;
  std::vector<FlatReference> samples_;
};

/// Fly `controller` along `ref` from x0 for options.duration on the plant: a Simulator
/// (sim/simulator.h) stepped with the controller's wrench at every instant. The wrench goes
/// through an Allocator(controller.model(), plant) (model/allocator.h): mixed with what the
/// controller believes, clamped to the plant's command range, reported back by Allocated.
/// `samples`, if given, must be `ref`'s (checked at t = 0); it replaces evaluating the reference
/// and its flatness map at every step when it covers the run (ReferenceSamples::Covers), and the
/// result is the same.
SimResult Simulate(const VehicleParams& plant, Controller& controller, const Reference& ref,
                   const State& x0, const SimOptions& options, const SampleOutput& output = {},
                   const ReferenceSamples* samples = nullptr);

}  // namespace mambosim
