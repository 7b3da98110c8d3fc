#pragma once
/// What the geometric tracking controllers share (docs/design.md §5.3): the desired force, the
/// desired frame built from it with its rate and angular acceleration, the attitude error on SO(3),
/// and the Mambo gain rule. Frames are §1's: I NED, B FRD, thrust f ≥ 0 along −z_B, so
/// m v̇ = m g e3 − f R e3 exactly as in Lee, Leok & McClamroch (2010), whose e3 also points down.

#include <Eigen/Core>

#include <mambosim/control/controller.h>
#include <mambosim/model/vehicle.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// The six numbers that set every geometric controller's gains (docs/design.md §5.3, "gains"):
/// each loop is a second-order system of natural frequency ω_n (rad/s) and damping ζ.
struct TrackingGains {
  double position_frequency_xy = 2.5;  // rad/s, north and east
  double position_frequency_z = 2.5;   // rad/s, down
  double position_damping = 0.9;
  double attitude_frequency_rp = 20.0;  // rad/s, roll and pitch
  double attitude_frequency_yaw = 8.0;  // rad/s, yaw (small yaw authority, §2.2)
  double attitude_damping = 0.8;
};

/// Declares the six keys (position_frequency_xy … attitude_damping) in the section being visited.
void VisitTrackingGains(Archive& a, TrackingGains& g);

/// The gains in the papers' form: k_x = m ω², k_v = 2 ζ ω m (N/m, N·s/m, per axis of I) and
/// k_R = J ω², k_Ω = 2 ζ ω J (N·m/rad, N·m·s/rad, per axis of B; J diagonal).
struct GeometricGains {
  Vector3d k_x, k_v, k_R, k_W;
};

/// The gain rule for a vehicle of mass m and inertia J. Throws std::invalid_argument when a
/// frequency or damping is not positive and finite.
GeometricGains GainsFor(const TrackingGains& g, const VehicleParams& model);

/// The body frame whose −z_B points along the desired force A (N, in I) and whose x_B is the
/// heading direction b1 = (cos ψ, sin ψ, 0) projected (Lee et al.: b3 = −A/‖A‖,
/// b2 = b3 × b1/‖b3 × b1‖, R = [b2 × b3, b2, b3]), with its body rate and angular acceleration
/// from Ȧ, Ä, ψ̇, ψ̈ (exact derivatives of the construction).
struct DesiredFrame {
  Matrix3d R_IB = Matrix3d::Identity();
  Vector3d w_B = Vector3d::Zero();      // rad/s, vee(Rᵀ Ṙ)
  Vector3d w_dot_B = Vector3d::Zero();  // rad/s², d/dt of w_B
};

/// Throws FlatnessError (control/flatness.h) when ‖A‖ is below m·kMinSpecificThrust or the
/// thrust direction is the heading's.
DesiredFrame DesiredFrameFromForce(const Vector3d& A, const Vector3d& A_dot, const Vector3d& A_ddot, double yaw,
                                   double yaw_rate, double yaw_accel, double mass);

/// e_R = ½ vee(R_dᵀ R − Rᵀ R_d): ≈ δθ for R = R_d Exp(δθ) (Lee et al. Eq. 10).
Vector3d AttitudeError(const Matrix3d& R_d, const Matrix3d& R);

/// vee of a skew matrix: (S(2,1), S(0,2), S(1,0)).
Vector3d Vee(const Matrix3d& S);

/// The shape every geometric tracking controller shares: the model it flies on, the gains the
/// gain rule gives it, and the desired frame of its last Step (for tests). Subclasses give Step
/// and Name; Reset clears nothing unless the subclass keeps state.
class TrackingController : public Controller {
 public:
  const VehicleParams& model() const override { return model_; }
  void Reset() override {}
  const GeometricGains& gains() const { return k_; }
  const DesiredFrame& desired() const { return desired_; }

 protected:
  TrackingController(const TrackingGains& gains, const VehicleParams& model)
      : model_(model), k_(GainsFor(gains, model)) {}

  VehicleParams model_;
  GeometricGains k_;
  DesiredFrame desired_;
};

}  // namespace mambosim
