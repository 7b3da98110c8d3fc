#pragma once
/// TG-ELQR: differential-flatness trajectory generator + error-state LQR + quaternion attitude PD
/// (the paper's Fig. 1, corrected as in docs/design.md §5.2). Per control step:
///   flat outputs → FlatState (flatness.h) → x̃ = x ⊖ x_ref (error_state.h)
///   → u = u_ref − K x̃,  u = (F, p, q, r),  u_ref = (F_ref, w_ref)   (paper §IV.D)
///   → attitude PD towards (q_target, w_cmd = u[1:3]) → τ_B (attitude.h)
///   → the wrench (F, τ_B), which the engine's Allocator mixes with this controller's model and
///     clamps to the motor command range (model/allocator.h).

#include <limits>
#include <memory>

#include <Eigen/Core>

#include <mambosim/control/attitude.h>
#include <mambosim/control/controller.h>
#include <mambosim/control/error_state.h>
#include <mambosim/control/flatness.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;

/// Where the LQR is linearised.
enum class Linearisation {
  kHover,     // paper: one K at hover, rotated with the reference heading ψ (the ZYX yaw of
              //   q_ref) each step, K_ψ = K_0 · blockdiag(R_z(ψ)ᵀ, I, I [, R_z(ψ)ᵀ for ∫δp])
              //   (docs/design.md §5.2; exact for a hover at ψ because max x = max y in Q)
  kReference  // re-solve the CARE about the current reference (q_ref, v_ref,B, w_ref) every
              //   `relinearise_every` steps (sign function; Newton–Kleinman warm-started from the
              //   gain in use as fallback; if both fail the gain in use is kept)
};

/// What the attitude PD tracks.
enum class AttitudeTarget {
  kTrajectory,  // paper: q_ref from the trajectory generator (open loop in the LQR's sense)
  kIntegrated   // q_cmd ← q_cmd ⊗ Exp(w_cmd Δt), integrated from the LQR's rate command
};

/// Where the integrated attitude target starts (after construction or Reset()).
enum class IntegratedTargetStart {
  kReference,       // q_cmd(0) = q_ref(0)
  kMeasured         // q_cmd(0) = the measured attitude at the first step
};

/// TG-ELQR settings. Defaults are the paper's (§IV.D Bryson maxima, hover linearisation, no
/// integral action, q_ref as attitude target), except the heading attitude (kHeading, which is the
/// paper's zero-yaw attitude up to O(tilt²) in yaw when ψ = 0, and follows a yaw reference).
struct TgElqrParams {
  // Bryson's rule (paper §IV.D): Q = diag(1/max²) over x̃ = (δp_I, δv_B, δθ_B), R = diag(1/max²)
  // over u = (F, p, q, r).
  Vector3d max_position_error = Vector3d(2.0, 2.0, 1.0);      // m, x y z in I
  Vector3d max_velocity_error = Vector3d(100.0, 100.0, 2.4);  // m/s, u v w in B
  Vector3d max_attitude_error = Vector3d(2.0, 2.0, 2.0);      // rad, δθ in B
  Vector3d max_rate = Vector3d(2.0, 2.0, 2.0);                // rad/s, δp δq δr
  double max_thrust = 0.5;                                    // N, δF

  // Inner loop (attitude.h): K_P, K_D per body axis and the optional w × J w feed-forward.
  AttitudeGains attitude;

  // Reference attitude from the thrust direction: kHeading (ZYX, follows ψ) | kMinimumTilt (paper).
  AttitudeMode attitude_mode = AttitudeMode::kHeading;

  Linearisation linearisation = Linearisation::kHover;
  int relinearise_every = 1;  // control steps between CARE re-solves (kReference only), ≥ 1

  // Integral action on δp_I (paper §VII's suggestion): the LQR is augmented to 12 states with
  // ξ = ∫δp_I dt (m·s, in I), weighted by Bryson's rule like the others. Anti-windup: ξ is clamped
  // to ±integral_limit per axis, and with conditional_integration an axis stops integrating in
  // the direction that grows |ξ_i| while the allocator reported the previous step's motor
  // commands saturated (Allocated).
  bool integral_action = false;
  Vector3d max_position_integral = Vector3d(1.0, 1.0, 1.0);   // m·s, Bryson max of ξ (x = y
                                                              //   keeps the K_ψ rotation exact)
  Vector3d integral_limit = Vector3d(0.5, 0.5, 0.5);          // m·s, |ξ_i| clamp
  bool conditional_integration = true;

  AttitudeTarget attitude_target = AttitudeTarget::kTrajectory;
  IntegratedTargetStart integrated_target_start = IntegratedTargetStart::kReference;
};

/// Declares the controller section's lqr, integral and attitude keys (configs/controllers/tgelqr.yaml).
void VisitTgElqrParams(Archive& a, TgElqrParams& p);

/// An LQR design of the controller (for `mambosim gains` and tests).
struct TgElqrGains {
  // 4×9, or 4×12 with integral action. Rows δF, δp, δq, δr (N, rad/s); columns δp_I (x y z),
  // δv_B (u v w), δθ_B (x y z) [, ξ_I (x y z)].
  MatrixXd K;
  VectorXcd closed_loop_poles;  // eigenvalues of A − B K, rad/s
  bool stable = false;          // every pole in the open left half plane
  double care_residual = 0.0;   // CareResult::residual
};

/// The hover design with what it was computed from: A, B (TgElqrDesignModel at hover) and Q, R
/// (BrysonWeights). A controller whose own inputs are these, bit for bit, takes its gains from it
/// instead of solving the CARE again (the configuration's validation designs the controller
/// once already, and the CARE is most of a TG-ELQR run's set-up).
struct TgElqrHoverDesign {
  MatrixXd A, B, Q, R;
  TgElqrGains gains;
};

/// What one Step computed (for logging and tests).
struct TgElqrStepInfo {
  FlatState reference;                     // the trajectory generator's output
  // x̃ (9) or (x̃, ξ) (12): sized at run time, stored inline (Step runs at 200 Hz, no allocation).
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kErrorStateDim + 3, 1> error_state;
  InputVector u_ref = InputVector::Zero(); // (F_ref, w_ref)
  InputVector u = InputVector::Zero();     // u_ref − K x̃ (F before clamping at 0)
  Quaterniond q_IB_target = Quaterniond::Identity();
  Vector3d w_B_cmd = Vector3d::Zero();     // rad/s
  bool gain_updated = false;               // kReference: the CARE was re-solved this step
  bool gain_update_failed = false;         // kReference: the re-solve failed; previous K kept
};

/// Bryson's-rule weights: Q (9×9, or 12×12 with integral action) and R (4×4).
struct LqrWeights {
  MatrixXd Q;
  MatrixXd R;
};
LqrWeights BrysonWeights(const TgElqrParams& params);

/// The design model about a reference: docs/design.md §5.2's (A, B), augmented with ξ̇ = δp_I when
/// integral_action is on.
struct DesignModel {
  MatrixXd A;
  MatrixXd B;
};
DesignModel TgElqrDesignModel(const TgElqrParams& params, const VehicleParams& vehicle,
                              const Quaterniond& q_IB_ref, const Vector3d& v_B_ref,
                              const Vector3d& w_B_ref);

/// The TG-ELQR controller. `vehicle` is the CONTROLLER's model (mass, inertia, rotor map, command
/// range); it may differ from the plant's.
class TgElqrController final : public Controller {
 public:
  /// Designs the hover LQR, or takes `design` when it was made from the same A, B, Q, R; throws
  /// std::invalid_argument on invalid params or a failed design.
  TgElqrController(const TgElqrParams& params, const VehicleParams& vehicle,
                   std::shared_ptr<const TgElqrHoverDesign> design = nullptr);

  /// One control step. Throws FlatnessError when the reference has no thrust direction.
  Wrench Step(double t, const State& x, const FlatOutput& ref) override;
  /// Takes the trajectory generator's output from ref.unit_state (scaled to the model's mass)
  /// when it was made under the model's gravity and this controller's attitude mode.
  Wrench StepWithFlatState(double t, const State& x, const FlatReference& ref) override;
  /// The allocator's saturation of the last step's commands: conditional integration's input.
  void Allocated(const Allocation& allocation) override { saturated_prev_ = allocation.saturated; }
  const VehicleParams& model() const override { return vehicle_; }
  void Reset() override;
  std::string Name() const override { return "tgelqr"; }

  /// The hover design K_0 (at ψ = 0), its closed-loop poles and stability.
  const TgElqrGains& hover_gains() const { return hover_; }
  /// The hover design with its inputs, to hand to another controller of the same model.
  const std::shared_ptr<const TgElqrHoverDesign>& hover_design() const { return design_; }
  /// The kHover gain at heading ψ: K_0 · blockdiag(R_z(ψ)ᵀ, I, I [, R_z(ψ)ᵀ]).
  MatrixXd HoverGainAtYaw(double yaw) const;
  /// The gain used by the last Step (K_ψ or the re-solved K).
  MatrixXd current_gain() const;
  /// ξ = ∫δp_I dt (m·s), zero unless integral_action.
  const Vector3d& position_integral() const { return integral_I_; }
  /// Diagnostics of the last Step.
  const TgElqrStepInfo& last_step() const { return info_; }
  const TgElqrParams& params() const { return params_; }

 private:
  using GainMatrix = Eigen::Matrix<double, kErrorInputDim, kErrorStateDim + 3>;
  using AugmentedError = Eigen::Matrix<double, kErrorStateDim + 3, 1>;

  void RotateHoverGain(double yaw, GainMatrix* K) const;
  bool ResolveGain(const FlatState& ref);
  // One step towards the trajectory generator's output fs.
  Wrench StepFrom(double t, const State& x, const FlatState& fs);

  TgElqrParams params_;
  VehicleParams vehicle_;
  AttitudeController attitude_;
  int n_;  // LQR state dimension: 9, or 12 with integral action
  LqrWeights weights_;
  TgElqrGains hover_;
  std::shared_ptr<const TgElqrHoverDesign> design_;
  GainMatrix K0_ = GainMatrix::Zero();  // hover gain, integral columns zero when unused

  // Controller state, cleared by Reset().
  GainMatrix K_ = GainMatrix::Zero();   // gain in use
  double K_yaw_ = std::numeric_limits<double>::quiet_NaN();  // rad: kHover, the heading K_ was rotated to
  Vector3d integral_I_ = Vector3d::Zero();  // m·s
  Quaterniond q_IB_cmd_ = Quaterniond::Identity();
  Vector3d w_B_cmd_prev_ = Vector3d::Zero();
  double t_prev_ = 0.0;
  long steps_ = 0;
  bool saturated_prev_ = false;  // the allocator's report on the last step's commands
  TgElqrStepInfo info_;
};

}  // namespace mambosim
