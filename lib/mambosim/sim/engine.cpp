#include <mambosim/sim/engine.h>

#include <mambosim/math/check.h>
#include <mambosim/model/mixer.h>
#include <mambosim/sim/simulator.h>

namespace mambosim {

Eigen::VectorXd PackState(const State& x, bool with_rotors) {
  Eigen::VectorXd y(with_rotors ? layout::kFullSize : layout::kRigidSize);
  y.segment<3>(layout::kP) = x.p_I;
  y.segment<3>(layout::kV) = x.v_I;
  y.segment<4>(layout::kQ) << x.q_IB.w(), x.q_IB.x(), x.q_IB.y(), x.q_IB.z();
  y.segment<3>(layout::kW) = x.w_B;
  if (with_rotors) y.segment<4>(layout::kRotor) = x.rotor_speed;
  return y;
}

State UnpackState(const double* y, bool with_rotors) {
  State x;
  x.p_I = Eigen::Map<const Vector3d>(y + layout::kP);
  x.v_I = Eigen::Map<const Vector3d>(y + layout::kV);
  x.q_IB = Quaterniond(y[layout::kQ], y[layout::kQ + 1], y[layout::kQ + 2], y[layout::kQ + 3]);
  x.w_B = Eigen::Map<const Vector3d>(y + layout::kW);
  if (with_rotors) x.rotor_speed = Eigen::Map<const Vector4d>(y + layout::kRotor);
  return x;
}

void PackDerivative(const StateDerivative& d, bool with_rotors, double* ydot) {
  Eigen::Map<Vector3d>(ydot + layout::kP) = d.p_I_dot;
  Eigen::Map<Vector3d>(ydot + layout::kV) = d.v_I_dot;
  Eigen::Map<Vector4d>(ydot + layout::kQ) = d.q_IB_dot;
  Eigen::Map<Vector3d>(ydot + layout::kW) = d.w_B_dot;
  if (with_rotors) Eigen::Map<Vector4d>(ydot + layout::kRotor) = d.rotor_speed_dot;
}

std::optional<SensorSuiteInfo> OnboardSensors(const SimOptions& options) {
  if (options.sensing.estimator.type == EstimatorType::kTruth) return std::nullopt;
  // The floor the onboard estimator measures altitude from (Simulator::Reset, OnboardEstimator).
  return DescribeSensors(options.sensing.suite, options.sensing.estimator.ground_z.value_or(options.termination.ground_z.value_or(0.0)));
}

State InitialStateOnReference(const VehicleParams& plant, const Reference& ref, double t,
                              AttitudeMode mode) {
  const FlatState fs = FlatToState(ref.Evaluate(t), plant.mass, plant.gravity, mode);
  State x;
  x.p_I = fs.p_I;
  x.v_I = fs.v_I;
  x.q_IB = fs.q_IB;
  x.w_B = fs.w_B;
  const Vector3d w_dot = FlatAngularAcceleration(ref, t, plant.mass, plant.gravity, mode);
  const Vector3d tau_B = plant.inertia * w_dot + fs.w_B.cross(plant.inertia * fs.w_B);
  const Vector4d thrusts = Mixer(plant).RotorThrusts(fs.thrust, tau_B).cwiseMax(0.0);
  x.rotor_speed = (thrusts / plant.thrust_coefficient).cwiseSqrt();
  return x;
}

ReferenceSamples::ReferenceSamples(const Reference& ref, double ts, long n, double gravity, AttitudeMode mode)
    : ts_(ts), gravity_(gravity), last_(n), mode_(mode) {
  MAMBOSIM_CHECK(n >= 0 && ts > 0.0, "ReferenceSamples: needs n ≥ 0 and ts > 0");
  samples_.reserve(static_cast<std::size_t>(n) + 1);
  // The engine's instants, computed as it computes them (k·ts, not a running sum).
  for (long k = 0; k <= n; ++k) samples_.push_back(EvaluateFlatReference(ref, static_cast<double>(k) * ts, gravity, mode));
}

SimResult Simulate(const VehicleParams& plant, Controller& controller, const Reference& ref,
                   const State& x0, const SimOptions& options, const SampleOutput& output,
                   const ReferenceSamples* samples) {
  Simulator sim(plant, controller.model(), ref, options, output, samples);
  controller.Reset();
  const bool wrench = controller.level() == CommandLevel::kWrench;
  const bool sensors = controller.reads_sensors();
  if (!sim.Reset(x0)) return sim.TakeResult();
  if (sensors && !sim.readings()) {
    // The configuration refuses it (CheckSensorInput); a caller in code may not have asked.
    sim.Fail(RunStatus::kControllerFailed, "controller '" + controller.Name() +
                                               "' reads the raw sensors, and this run has no onboard estimator "
                                               "(estimator.type truth)");
    return sim.TakeResult();
  }
  while (sim.Observe()) {
    bool applied = false;
    try {
      // A flight code reads what the onboard estimator received at this instant, then steps.
      if (sensors) controller.ReadSensors(*sim.readings());
      // A wrench controller's step as it always was; another level's through Apply.
      if (wrench) {
        const Wrench u = controller.StepWithFlatState(sim.time(), sim.estimate(), sim.reference());
        applied = sim.ApplyWrench(u);
      } else {
        const Command c = controller.StepCommand(sim.time(), sim.estimate(), sim.reference());
        applied = sim.Apply(c);
      }
    } catch (const std::exception& e) {
      sim.Fail(RunStatus::kControllerFailed, e.what());
      break;
    }
    if (!applied) break;
    // Saturation goes back to the controller before its next step (anti-windup); with an
    // actuation delay it is the saturation of the command just computed, not of the one held.
    controller.Allocated(sim.allocation());
    if (!sim.Advance()) break;
  }
  return sim.TakeResult();
}

}  // namespace mambosim
