#pragma once
/// Incremental nonlinear dynamic inversion of the attitude (Smeur, Chu & de Croon, "Adaptive
/// incremental nonlinear dynamic inversion for attitude control of micro air vehicles", JGCD 2016)
/// under a differential-flatness outer loop (as in Tal & Karaman, "Accurate tracking of aggressive
/// quadrotor trajectories using incremental nonlinear dynamic inversion and differential flatness",
/// T-CST 2021), docs/design.md §5.3:
///   τ = τ̂_f + J (α_des − Ω̇_f),
/// Ω̇_f the low-passed angular acceleration (backward difference of the gyro), τ̂_f the same filter
/// on the torque the rotors gave over the last period. The Mambo measures no rotor speed: τ̂ comes
/// from the controller's motor model — the first-order lag ω̇ = (ω_cmd − ω)/τ_m driven by the
/// allocator's (clamped) commands — so saturation and the lag are in it, a plant's rotor
/// mismatch is not.

#include <optional>

#include <Eigen/Core>

#include <mambosim/control/geometric.h>

namespace mambosim {

struct IndiParams {
  TrackingGains gains;
  double filter_frequency = 20.0;  // rad/s, natural frequency of the second-order low-pass
  double filter_damping = 0.55;    // its damping
};

/// Declares the controller section's keys: `params:` holding the gains (VisitTrackingGains) and
/// the filter's frequency and damping.
void VisitIndiParams(Archive& a, IndiParams& p);

/// A second-order low-pass ω²/(s² + 2ζωs + ω²) discretised by Tustin's rule, on 3-vectors.
class LowPass2 {
 public:
  LowPass2(double frequency, double damping, double ts);
  /// Start in steady state at x.
  void Reset(const Vector3d& x);
  Vector3d Step(const Vector3d& x);
  double b0, b1, b2, a1, a2;  // y_k = b0 x_k + b1 x_{k−1} + b2 x_{k−2} − a1 y_{k−1} − a2 y_{k−2}

 private:
  Vector3d x1_ = Vector3d::Zero(), x2_ = Vector3d::Zero(), y1_ = Vector3d::Zero(), y2_ = Vector3d::Zero();
};

class IndiController final : public TrackingController {
 public:
  IndiController(const IndiParams& params, const VehicleParams& model);
  Wrench Step(double t, const State& x, const FlatOutput& ref) override;
  /// The commands the allocator made (ω_cmd = √(c·cmd)) drive the motor model over the period
  /// until the next Step (whose t gives its length; the filter is discretised at the first).
  void Allocated(const Allocation& allocation) override;
  void Reset() override;
  std::string Name() const override { return "indi"; }

  /// The motor model's rotor speeds at the last Step (rad/s) and the mean torque they gave over
  /// the period before it (N·m); zero before the second Step.
  const Vector4d& rotor_speed_estimate() const { return w_rotor_; }
  const Vector3d& torque_estimate() const { return tau_mean_; }
  /// α_des of the last Step (rad/s², B).
  const Vector3d& angular_acceleration_command() const { return alpha_des_; }

 private:
  void PropagateMotors(double dt);

  IndiParams params_;
  std::optional<LowPass2> alpha_filter_, tau_filter_;
  bool have_command_ = false;    // a previous Step and its allocation exist
  double t_prev_ = 0.0;
  Vector3d w_prev_ = Vector3d::Zero();
  Vector4d w_cmd_ = Vector4d::Zero();
  Vector4d w_rotor_ = Vector4d::Zero();
  Vector3d tau_mean_ = Vector3d::Zero();
  Vector3d alpha_des_ = Vector3d::Zero();
};

}  // namespace mambosim
