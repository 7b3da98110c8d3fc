#pragma once
/// The closed loop one control period at a time (docs/design.md §3): at each instant t_k = k·ts
/// the engine observes (the true state, the reference, what the estimator gives the controller),
/// takes a command, logs the instant and integrates the plant to t_k+1. Simulate is a loop over
/// these steps with a Controller; a stepping caller (Python, a learning environment) gives the
/// commands itself. One code path: a stepped run equals Simulate's bit for bit.

#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <mambosim/control/inner_loops.h>
#include <mambosim/model/allocator.h>
#include <mambosim/model/loads.h>
#include <mambosim/sim/engine.h>
#include <mambosim/sim/termination.h>

namespace mambosim {

/// What a command at any level makes (docs/design.md §3.1): the motor commands within the
/// hardware's range and the wrench logged (the one asked for; at the motor levels, what the
/// model's mixer makes of the clamped commands). Simulator::Apply and the batched VecSimulator.
struct Actuation {
  Allocation allocation;
  Wrench u;
};
/// The wrench and its motor commands are finite (else the run ends controller_failed).
inline bool Finite(const Allocation& a, const Wrench& u) {
  return a.motor_cmd.allFinite() && std::isfinite(u.thrust) && u.tau_B.allFinite();
}
/// `loops` flies the levels above the wrench on `estimate` (their integrators step).
Actuation Actuate(const Allocator& allocator, InnerLoops& loops, const Command& c, const State& estimate);
/// The gains of the inner loops of a run with `o`: the FCS's, at its control period.
PidParams InnerLoopGains(const SimOptions& o);

class Simulator final : private PlantProbe {
 public:
  /// `model`: the vehicle commands are mixed with (the controller's model(), the flight
  /// software's); `plant`: the vehicle flown. `samples`, if given, must be `ref`'s (checked at
  /// t = 0) and are used when they cover the run (ReferenceSamples::Covers).
  Simulator(const VehicleParams& plant, const VehicleParams& model, const Reference& ref, const SimOptions& options,
            const SampleOutput& output = {}, const ReferenceSamples* samples = nullptr);
  ~Simulator() override;
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Starts (again) at x0 at t = 0: the integrator, the estimator, the wind, the delay line and
  /// the log start afresh. False when x0 already ends the run (logged; result() says why).
  bool Reset(const State& x0);
  /// Begins instant k: the sample's state, reference and wind, and the estimate. False when the
  /// estimator or the reference's attitude failed (the run ends controller_failed).
  bool Observe();
  /// The wrench commanded at t_k, mixed and clamped by the allocator. False when it (or its
  /// motor commands) is not finite (the run ends controller_failed, the instant is not logged).
  bool ApplyWrench(const Wrench& u);
  /// Motor commands at t_k directly, clamped to the plant's range; the logged wrench is what the
  /// model's mixer makes of the clamped commands. False when not finite.
  bool ApplyMotors(const Vector4d& motor_cmd);
  /// A command at any level (control/command.h): motors and rotor speeds past the mixer, the
  /// levels above the wrench through the FCS's inner loops (InnerLoops, on the estimate).
  bool Apply(const Command& c);
  /// Logs the instant and flies to the next. False when the run ended: its full duration, or a
  /// termination (the state that ended it is logged too).
  bool Advance();
  /// Ends the run at this instant as `status`, "t = ... s: what" (a controller that threw).
  void Fail(RunStatus status, const std::string& what);

  long step() const { return k_; }
  double time() const { return sample_.t; }
  /// The true state at t_k.
  const State& state() const { return x_; }
  /// What the controller sees at t_k (after Observe).
  const State& estimate() const { return *estimate_; }
  /// The sensor readings the onboard estimator received at t_k (after Observe); nullptr when the
  /// estimator reads no sensors (estimator.type truth).
  const SensorReadings* readings() const { return readings_; }
  /// The reference and its unit-mass flat state at t_k (after Observe).
  const FlatReference& reference() const { return *reference_; }
  /// The instant being made: state, reference, wind, estimate, command.
  const Sample& sample() const { return sample_; }
  /// What the allocator made of the last command (after Apply).
  const Allocation& allocation() const { return allocation_; }
  /// The run has ended: no more steps.
  bool done() const { return done_; }
  /// Steps of the whole duration: the last instant is k = steps().
  long steps() const { return n_steps_; }
  /// Status, message, end time, the log (if kept) and CVODE's counters so far.
  const SimResult& result();
  SimResult TakeResult();
  const Allocator& allocator() const { return allocator_; }

 private:
  Vector3d AccelerationAt(long k) override;
  void Rhs(double t, const double* y, double* ydot);
  const FlatReference& ReferenceAt(long k);
  Quaterniond ReferenceAttitude(const FlatReference& r) const;
  bool Allocated(const Allocation& a, const Wrench& u);
  void Emit(const Sample& s);
  void End(RunStatus status, std::string message);

  VehicleParams plant_;
  const Reference& ref_;
  SimOptions options_;
  SampleOutput output_;
  const ReferenceSamples* samples_;
  bool with_rotors_;
  long n_steps_;
  Allocator allocator_;
  std::unique_ptr<WindField> wind_;
  std::vector<std::unique_ptr<LoadElement>> loads_;
  bool loads_use_attitude_ = false;
  std::unique_ptr<Estimator> estimator_;
  const SensorReadings* readings_ = nullptr;  // estimator_->readings(): where its readings are, if any
  std::optional<TerminationMonitor> monitor_;
  std::unique_ptr<CvodeIntegrator> integrator_;
  InnerLoops inner_loops_;

  // The run.
  State x0_, x_;
  Eigen::VectorXd y_, y_dot_;
  Vector4d held_cmd_ = Vector4d::Zero();  // within the command range: what Allocate returns
  std::deque<Vector4d> pending_cmds_;     // the actuation delay line
  FlatReference evaluated_;
  const FlatReference* reference_ = nullptr;
  const State* estimate_ = &x_;  // the estimator's, valid until its next Estimate
  Sample sample_;
  Allocation allocation_;
  long k_ = 0;
  bool done_ = true;
  SimResult result_;
};

}  // namespace mambosim
