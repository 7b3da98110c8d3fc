#pragma once
/// The default controller: the MathWorks Parrot Minidrone flight control system (R2021a), a
/// cascaded PID on Euler angles (docs/design.md §5.1). Gains come from configs/controllers/pid.yaml.

#include <mambosim/control/controller.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

/// Gains and limits of the Simulink flight control system. Signs follow Simulink: the altitude
/// loop produces a signed total force, negative = up.
struct PidParams {
  double ts = 0.005;                 // s, control period (forward-Euler integrator gain)
  // XY loop, heading frame.
  double xy_error_limit = 3.0;       // m, saturation of each heading-frame position error
  double xy_p = 0.24;                // rad/m
  double xy_d = 0.1;                 // rad/(m/s), on body-frame velocity
  // Attitude loop.
  double pitch_p = 0.013, pitch_i = 0.01, pitch_d = 0.002;   // N·m/rad, N·m/(rad·s), N·m/(rad/s)
  double roll_p = 0.01, roll_i = 0.01, roll_d = 0.0028;
  double integrator_limit = 2.0;     // rad·s, clamp of both attitude integrators
  double anti_windup_gain = 0.001;   // 1/s·…, feedback of the delayed integrator output
  // Yaw loop.
  double yaw_p = 0.004, yaw_d = 0.0012;  // N·m/rad, N·m/(rad/s)
  bool wrap_yaw_error = true;        // Simulink does not wrap; we do by default
  // Altitude loop.
  double z_p = 0.8, z_d = 0.3;       // N/m, N/(m/s)
  double thrust_limit_fraction = 0.92;  // |F| ≤ 4 · fraction · max rotor thrust (1.20204 N)
};

/// The Simulink FCS's attitude loop: PID on roll and pitch (forward-Euler integrators, clamped,
/// with the anti-windup feedback of their delayed output), PD on yaw, derivative on the body
/// rates (docs/design.md §5.1). PidController is its position loop on top of this; the attitude
/// command level (control/command.h) flies it alone.
class SimulinkAttitudeLoop {
 public:
  explicit SimulinkAttitudeLoop(const PidParams& gains) : p_(gains) {}
  /// τ_B for the attitude references, from the state's ZYX Euler angles and body rates.
  Vector3d Torque(const Vector3d& euler, const Vector3d& w_B, double roll_ref, double pitch_ref, double yaw_ref);
  void Reset();

 private:
  // Simulink Discrete-Time Integrator, forward Euler, saturated, with the anti-windup input
  // e − k_aw · (its output one step earlier).
  struct Integrator {
    double state = 0.0;        // x[k]
    double prev_output = 0.0;  // y[k−1]
  };
  double StepIntegrator(Integrator& integ, double error) const;

  PidParams p_;
  Integrator pitch_integrator_, roll_integrator_;
};

/// Roll and pitch references (rad) and the thrust magnitude (N, along −z_B).
struct AttitudeSetpoint {
  double roll = 0.0, pitch = 0.0, thrust = 0.0;
};

/// The Simulink FCS's position loop: the heading-frame position error (saturated) through a PD
/// with the derivative on the body-frame velocity → roll and pitch references; the altitude PD
/// with the hover feed-forward −m g (model's mass), saturated at ±thrust_limit → the thrust.
/// `euler`: the state's ZYX angles.
AttitudeSetpoint SimulinkPositionLoop(const PidParams& gains, const VehicleParams& model, double thrust_limit,
                                      const State& x, const Vector3d& euler, const Vector3d& p_ref);

/// Declares the `gains:` keys (configs/controllers/pid.yaml); `ts` is the scenario's control period.
void VisitPidParams(Archive& a, PidParams& p);

class PidController final : public Controller {
 public:
  /// `model` is the controller's view of the vehicle (mass for the hover feed-forward and the
  /// thrust limit; geometry and thrust map for the allocator's mixing); it may differ from the plant.
  PidController(const PidParams& params, const VehicleParams& model);

  /// The wrench of Simulink's FCS before its Q2Ts mixer: thrust F = −(signed altitude force) and
  /// τ_B = (roll, pitch, yaw) torques; the engine's allocator is the Q2Ts block.
  Wrench Step(double t, const State& x, const FlatOutput& ref) override;
  // Allocated() is not overridden: the Simulink FCS's anti-windup is each attitude integrator's
  // own clamp and the feedback of its delayed output (StepIntegrator); it never sees the motors'
  // saturation, so neither does this controller.
  const VehicleParams& model() const override { return model_; }
  void Reset() override;
  std::string Name() const override { return "pid"; }

  const PidParams& params() const { return params_; }
  /// Saturation of the signed altitude force (N).
  double thrust_limit() const { return thrust_limit_; }

 private:
  PidParams params_;
  VehicleParams model_;
  double thrust_limit_;        // N
  SimulinkAttitudeLoop attitude_;
};

}  // namespace mambosim
