#include <mambosim/model/wind.h>

#include <algorithm>
#include <cmath>

namespace mambosim {

namespace {
constexpr double kFoot = 0.3048;  // m
}  // namespace

DrydenScales DrydenLowAltitude(double wind_speed_20ft, double height) {
  // MIL-F-8785C §3.7.2.3 low-altitude model (h < 1000 ft), h and L in ft.
  const double h_ft = std::clamp(height / kFoot, 10.0, 1000.0);
  const double d = 0.177 + 0.000823 * h_ft;
  DrydenScales p;
  const double L_uv = h_ft / std::pow(d, 1.2) * kFoot;
  p.length_scale = Vector3d(L_uv, L_uv, h_ft * kFoot);
  const double sigma_w = 0.1 * wind_speed_20ft;
  const double sigma_uv = sigma_w / std::pow(d, 0.4);
  p.sigma = Vector3d(sigma_uv, sigma_uv, sigma_w);
  return p;
}

DrydenScales ResolveDrydenScales(const DrydenParams& d) {
  DrydenScales p = DrydenLowAltitude(d.wind_speed_20ft.value_or(0.0), d.height);
  if (d.sigma) p.sigma = *d.sigma;
  if (d.length_scale) p.length_scale = *d.length_scale;
  return p;
}

std::string DrydenProblem(const DrydenParams& d) {
  if (d.wind_speed_20ft || (d.sigma && d.length_scale)) return "";
  return "give wind_speed_20ft (the MIL-F-8785C low-altitude intensities and scale lengths) or both sigma and "
         "length_scale";
}

void VisitDiscreteGust(Archive& s, DiscreteGust& g) {
  s.Number("start_time", g.start_time, kNonNegative, true, {"s", "when the gust starts"});
  s.Number("length", g.length, kPositive, true, {"m", "d_m: it builds up over x = V (t − start_time) ∈ [0, d_m]"});
  s.Vec3("amplitude", g.amplitude_I, kAnyNumber, true, {"m/s", "V_m, in I"});
  s.OptionalNumber("hold_time", g.hold_time, kNonNegative,
                   {"s", "at V_m, then the mirror-image ramp down; ~ = stays (the standard)"});
}

void VisitDrydenParams(Archive& s, DrydenParams& d) {
  s.OptionalNumber("wind_speed_20ft", d.wind_speed_20ft, kNonNegative,
                   {"m/s", "W20: MIL-F-8785C low-altitude intensities and scales (or sigma and length_scale)"});
  s.Number("height", d.height, kPositive, false, {"m", "above ground, for the low-altitude forms (clamped to [10, 1000] ft)"});
  s.OptionalVec3("sigma", d.sigma, kNonNegative, {"m/s", "[σu, σv, σw], replaces the W20 values"});
  s.OptionalVec3("length_scale", d.length_scale, kPositive, {"m", "[Lu, Lv, Lw], replaces the W20 values"});
  s.UInt64("seed", d.seed, false, {"", "seed of the turbulence"});
}

void VisitWindParams(Archive& a, WindParams& w) {
  a.Vec3("mean", w.mean_I, kAnyNumber, false, {"m/s", "constant wind in I (or disturbance.wind, not both)"});
  a.Number("airspeed_floor", w.airspeed_floor, kPositive, false,
           {"m/s", "V of the frozen turbulence field = max(|mean|, airspeed_floor)"});
  a.OptionalSection("gust", w.gust, VisitDiscreteGust, {"", "a MIL-F-8785C discrete (1 − cos) gust; absent = none"});
  a.OptionalSection("dryden", w.dryden, VisitDrydenParams, {"", "Dryden turbulence; absent = none"});
}

double FrozenFieldAirspeed(const WindParams& w) { return std::max(w.mean_I.norm(), w.airspeed_floor); }

Vector3d GustVelocity(const DiscreteGust& g, double airspeed, double t) {
  // Fraction of V_m reached, (1 − cos(π x/d_m))/2 with x = V (t − t_start), then held.
  const double ramp_time = g.length / airspeed;  // s
  auto ramp = [&](double tau) {
    if (tau <= 0.0) return 0.0;
    if (tau >= ramp_time) return 1.0;
    return 0.5 * (1.0 - std::cos(M_PI * tau / ramp_time));
  };
  double f = ramp(t - g.start_time);
  if (g.hold_time) f -= ramp(t - g.start_time - ramp_time - *g.hold_time);  // mirror-image ramp down
  return f * g.amplitude_I;
}

Matrix3d TurbulenceAxes(const Vector3d& mean_I) {
  const double horizontal = mean_I.head<2>().norm();
  const double heading = horizontal > 0.0 ? std::atan2(mean_I.y(), mean_I.x()) : 0.0;
  return Eigen::AngleAxisd(heading, Vector3d::UnitZ()).toRotationMatrix();
}

namespace {

// 8-point Gauss–Legendre rule on [−1, 1] (exact for polynomials up to degree 15).
constexpr double kGaussNodes[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
constexpr double kGaussWeights[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

}  // namespace

DrydenTurbulence::SecondOrder DrydenTurbulence::MakeSecondOrder(double sigma, double T, double h) {
  // (1 + √3 T s)/(1 + T s)²: state x = (y, ẏ) of ÿ + 2a ẏ + a² y = η (a = 1/T, η unit white
  // noise), output c (y + √3 T ẏ). Stationary covariance P = diag(T³/4, T/4), so the output
  // variance is c² (T³/4 + 3T² T/4) = c² T³: c = σ / T^{3/2}.
  SecondOrder f;
  const double a = 1.0 / T;
  const double e = std::exp(-a * h);
  f.phi << e * (1.0 + a * h), e * h, -e * a * a * h, e * (1.0 - a * h);  // e^{A h}
  f.c << sigma / std::pow(T, 1.5), sigma / std::pow(T, 1.5) * std::sqrt(3.0) * T;
  // Q_d = ∫_0^h e^{As} B Bᵀ e^{Aᵀs} ds with e^{As} B = e^{−as} (s, 1 − a s), by Gauss–Legendre on
  // sub-intervals with a·Δs ≤ 1 (error ≲ 1e-14 relative). P − Φ P Φᵀ is the same matrix but loses
  // ~(T/h)³ of its precision to cancellation when h ≪ T.
  const int pieces = std::max(1, static_cast<int>(std::ceil(a * h)));
  const double ds = h / pieces;
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  for (int p = 0; p < pieces; ++p) {
    const double mid = (p + 0.5) * ds;
    for (int i = 0; i < 4; ++i) {
      for (const double sign : {-1.0, 1.0}) {
        const double s = mid + sign * kGaussNodes[i] * 0.5 * ds;
        const Eigen::Vector2d g = std::exp(-a * s) * Eigen::Vector2d(s, 1.0 - a * s);
        Q += kGaussWeights[i] * 0.5 * ds * g * g.transpose();
      }
    }
  }
  f.noise_chol = Q.llt().matrixL();
  return f;
}

DrydenTurbulence::DrydenTurbulence(const DrydenParams& p, double airspeed, double sample_period,
                                   const Matrix3d& R_I_turb)
    : noise_(p.seed), R_I_turb_(R_I_turb) {
  const DrydenScales scales = ResolveDrydenScales(p);
  const Vector3d T = scales.length_scale / airspeed;  // s, time constants of the frozen field
  u_phi_ = std::exp(-sample_period / T.x());
  u_noise_ = scales.sigma.x() * std::sqrt(-std::expm1(-2.0 * sample_period / T.x()));
  sigma_u_ = scales.sigma.x();
  v_ = MakeSecondOrder(scales.sigma.y(), T.y(), sample_period);
  w_ = MakeSecondOrder(scales.sigma.z(), T.z(), sample_period);
  // Start in the stationary distribution: u ~ N(0, σ_u²), x ~ N(0, diag(T³/4, T/4)).
  u_ = sigma_u_ * noise_.Normal();
  for (auto* f : {&v_, &w_}) {
    const double Tf = f == &v_ ? T.y() : T.z();
    const double a = noise_.Normal();
    const double b = noise_.Normal();
    f->x = Eigen::Vector2d(std::sqrt(Tf * Tf * Tf / 4.0) * a, std::sqrt(Tf / 4.0) * b);
  }
  current_I_ = R_I_turb_ * CurrentUvw();
}

double DrydenTurbulence::StepSecondOrder(SecondOrder& f) {
  const double a = noise_.Normal();
  const double b = noise_.Normal();
  f.x = f.phi * f.x + f.noise_chol * Eigen::Vector2d(a, b);
  return f.c * f.x;
}

Vector3d DrydenTurbulence::CurrentUvw() const { return Vector3d(u_, v_.c * v_.x, w_.c * w_.x); }

void DrydenTurbulence::Step() {
  u_ = u_phi_ * u_ + u_noise_ * noise_.Normal();
  StepSecondOrder(v_);
  StepSecondOrder(w_);
  current_I_ = R_I_turb_ * CurrentUvw();
}

MilSpecWind::MilSpecWind(const WindParams& params, const Vector3d& extra_I, double ts)
    : p_(params), extra_I_(extra_I), ts_(ts), airspeed_(FrozenFieldAirspeed(params)) {
  if (p_.dryden) {
    turbulence_.emplace(*p_.dryden, airspeed_, ts_, TurbulenceAxes(p_.mean_I));
    turbulence_k_ = turbulence_->current_I();
    turbulence_->Step();
    turbulence_next_ = turbulence_->current_I();
  }
}

void MilSpecWind::Advance(long k) {
  if (turbulence_ && k > 0) {
    turbulence_k_ = turbulence_next_;
    turbulence_->Step();
    turbulence_next_ = turbulence_->current_I();
  }
  t_k_ = static_cast<double>(k) * ts_;
}

Vector3d MilSpecWind::VelocityAt(double t, const Vector3d& /*p_I*/) const {
  Vector3d w_I = extra_I_ + p_.mean_I;
  if (p_.gust) w_I += GustVelocity(*p_.gust, airspeed_, t);
  if (turbulence_) w_I += turbulence_k_ + ((t - t_k_) / ts_) * (turbulence_next_ - turbulence_k_);
  return w_I;
}

}  // namespace mambosim
