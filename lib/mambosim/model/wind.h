#pragma once
/// Wind in I (docs/design.md §11): a constant mean, the MIL-F-8785C discrete (1 − cos) gust and
/// Dryden turbulence (MIL-F-8785C / MIL-HDBK-1797 low-altitude forms), each optional. The wind acts
/// on the vehicle only through its air-relative velocity (body drag, rotor aerodynamics).

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include <mambosim/math/random.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// MIL-F-8785C discrete gust: v = (V_m/2)(1 − cos(π x/d_m)) for 0 ≤ x ≤ d_m, V_m beyond, with x the
/// distance the frozen field has moved past the vehicle since start_time (x = V (t − start_time)).
struct DiscreteGust {
  double start_time = 0.0;                  // s
  double length = 1.0;                      // m, d_m: distance over which the gust builds up
  Vector3d amplitude_I = Vector3d::Zero();  // m/s, V_m (a vector in I)
  /// s at full amplitude before the mirror-image ramp back to 0; none = the standard's shape
  /// (the gust stays at V_m).
  std::optional<double> hold_time;
};

/// DiscreteGust's keys: name, bounds, unit and doc line, once (schema/archive.h).
void VisitDiscreteGust(Archive& a, DiscreteGust& g);

/// Dryden turbulence as configured: MIL-F-8785C low-altitude intensities and scale lengths from W20
/// and the height, or explicit ones (each replaces the W20 value), of the longitudinal (u, along
/// the mean wind), lateral (v, horizontal, 90° to the right of u) and vertical (w, down) components.
struct DrydenParams {
  std::optional<double> wind_speed_20ft;  // m/s, W20
  double height = 3.048;                  // m above ground for the low-altitude forms (≥ 10 ft used)
  std::optional<Vector3d> sigma;          // m/s, σ_u σ_v σ_w
  std::optional<Vector3d> length_scale;   // m, L_u L_v L_w
  std::uint64_t seed = 1;
};

/// DrydenParams' keys, once.
void VisitDrydenParams(Archive& a, DrydenParams& d);

/// Why `d` describes no turbulence ("" if it does): it needs W20 or both sigma and length_scale.
std::string DrydenProblem(const DrydenParams& d);

/// The intensities and scale lengths a DrydenParams gives.
struct DrydenScales {
  Vector3d sigma = Vector3d::Zero();         // m/s, σ_u σ_v σ_w
  Vector3d length_scale = Vector3d::Ones();  // m, L_u L_v L_w
};

/// MIL-F-8785C low-altitude intensities and scales for the wind speed W20 at 20 ft (6.1 m) and the
/// height h above ground. With h in ft: L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2,
/// σ_w = 0.1 W20, σ_u = σ_v = σ_w/(0.177 + 0.000823 h)^0.4. h is clamped to [10, 1000] ft, the
/// range of the low-altitude model (below 10 ft L_w = h would vanish at the ground).
DrydenScales DrydenLowAltitude(double wind_speed_20ft, double height);

/// `d`'s scales: DrydenLowAltitude of its W20 (0 without) and height, then sigma and length_scale
/// where given.
DrydenScales ResolveDrydenScales(const DrydenParams& d);

/// The `wind` section (docs/design.md §11): a constant mean, a gust and turbulence, each optional.
struct WindParams {
  Vector3d mean_I = Vector3d::Zero();  // m/s, constant
  /// m/s: V of the frozen field is max(|mean|, floor). A hovering multirotor has no airspeed of its
  /// own, and V = 0 would freeze the turbulence (time constants L/V → ∞).
  double airspeed_floor = 1.0;
  std::optional<DiscreteGust> gust;
  std::optional<DrydenParams> dryden;
};

/// WindParams' keys, once.
void VisitWindParams(Archive& a, WindParams& w);

/// V of the frozen turbulence field, m/s.
double FrozenFieldAirspeed(const WindParams& w);

/// The discrete gust's velocity in I at time t (frozen field moving at V).
Vector3d GustVelocity(const DiscreteGust& g, double airspeed, double t);

/// The rotation from the turbulence axes (u along the horizontal mean wind, or north without one;
/// v to its right; w down) into I.
Matrix3d TurbulenceAxes(const Vector3d& mean_I);

/// Dryden turbulence sampled every h seconds, each filter discretised exactly (zero-order-hold
/// equivalent of the white-noise-driven state space: the sampled process has exactly the Dryden
/// autocorrelation at the sample instants). The filters start in their stationary distribution,
/// so the turbulence is statistically the same from t = 0 on.
///   u: H_u(s) = σ_u √(2L_u/(πV)) / (1 + T_u s), R_u(τ) = σ_u² e^{−τ/T_u};
///   v, w: H(s) = σ √(L/(πV)) (1 + √3 T s)/(1 + T s)², R(τ) = σ² e^{−τ/T} (1 − τ/(2T)); T = L/V.
class DrydenTurbulence {
 public:
  DrydenTurbulence(const DrydenParams& p, double airspeed, double sample_period, const Matrix3d& R_I_turb);
  /// The turbulence velocity in I at the current sample instant.
  const Vector3d& current_I() const { return current_I_; }
  /// Advance one sample period.
  void Step();
  /// Components (u, v, w) in the turbulence axes at the current instant.
  Vector3d CurrentUvw() const;

 private:
  struct SecondOrder {  // x = (y, ẏ) of (s + a)² with the output y + √3 T ẏ, scaled
    Eigen::Matrix2d phi;
    Eigen::Matrix2d noise_chol;  // Q_d = P − Φ P Φᵀ = L Lᵀ
    Eigen::RowVector2d c;
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
  };
  static SecondOrder MakeSecondOrder(double sigma, double T, double h);
  double StepSecondOrder(SecondOrder& f);

  NormalRandom noise_;
  double u_phi_ = 0.0, u_noise_ = 0.0, u_ = 0.0;  // first order: x' = e^{−h/T} x + σ √(1 − e^{−2h/T}) n
  double sigma_u_ = 0.0;
  SecondOrder v_, w_;
  Matrix3d R_I_turb_;
  Vector3d current_I_ = Vector3d::Zero();
};

/// A wind field the engine samples: advanced once per control period, read anywhere inside it.
class WindField {
 public:
  virtual ~WindField() = default;
  /// Moves the field to the control instant t_k = k·ts (k = 0, 1, ... in order).
  virtual void Advance(long k) = 0;
  /// The wind velocity in I at time t of the current period [t_k, t_k+1] at position p_I, m/s.
  virtual Vector3d VelocityAt(double t, const Vector3d& p_I) const = 0;
};

/// The field of WindParams plus a constant `extra_I` (the disturbance's wind): mean + discrete
/// gust (continuous in t) + Dryden turbulence, the turbulence sampled exactly at the control
/// instants and interpolated linearly inside each period (continuous, so CVODE sees no jump).
/// Uniform in space: a frozen field at the scale of a vehicle.
class MilSpecWind final : public WindField {
 public:
  MilSpecWind(const WindParams& params, const Vector3d& extra_I, double ts);
  void Advance(long k) override;
  Vector3d VelocityAt(double t, const Vector3d& p_I) const override;

 private:
  WindParams p_;
  Vector3d extra_I_;
  double ts_, airspeed_;
  std::optional<DrydenTurbulence> turbulence_;
  Vector3d turbulence_k_ = Vector3d::Zero(), turbulence_next_ = Vector3d::Zero();
  double t_k_ = 0.0;
};

}  // namespace mambosim
