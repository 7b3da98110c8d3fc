// Wind (docs/design.md §11), built in code: the MIL-F-8785C discrete gust and low-altitude Dryden
// forms against their closed forms, Dryden turbulence statistics against its spectrum, and every
// wind field's statistics through the WindField interface (the contract a new field must meet).
// The wind in closed loop: tests/test_wind_flight.cpp.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/model/wind.h>

namespace mambosim {
namespace {

TEST(Wind, LowAltitudeDrydenScalesAndIntensitiesOfMilF8785C) {
  // GIVEN W20 = 5 m/s at the model's lowest height (10 ft) and at 100 m
  const DrydenScales low = DrydenLowAltitude(5.0, 1.0);  // 1 m is below 10 ft: clamped
  const DrydenScales high = DrydenLowAltitude(5.0, 100.0);
  // THEN L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2, σ_w = 0.1 W20, σ_u/σ_w = (…)^−0.4, with
  // values worked by hand (h in ft): at 10 ft, L_u = 75.64 ft = 23.055 m, σ_u/σ_w = 1.96298; at
  // 328.08 ft, L_u = 262.79 m, σ_u/σ_w = 1.37998.
  constexpr double kHandTol = 1e-4;  // relative: the hand values carry 6 digits
  EXPECT_NEAR(low.length_scale.z(), 3.048, 3.048 * kHandTol);
  EXPECT_NEAR(low.length_scale.x(), 23.0548, 23.0548 * kHandTol);
  EXPECT_EQ(low.length_scale.x(), low.length_scale.y());
  EXPECT_NEAR(low.sigma.z(), 0.5, 1e-15);
  EXPECT_NEAR(low.sigma.x() / low.sigma.z(), 1.962978, 1.962978 * kHandTol);
  EXPECT_EQ(low.sigma.x(), low.sigma.y());
  EXPECT_NEAR(high.length_scale.z(), 100.0, 100.0 * kHandTol);
  EXPECT_NEAR(high.length_scale.x(), 262.794, 262.794 * kHandTol);
  EXPECT_NEAR(high.sigma.x() / high.sigma.z(), 1.379977, 1.379977 * kHandTol);
}

TEST(Wind, DiscreteGustIsTheOneMinusCosineRampOfMilF8785C) {
  // GIVEN V_m = (2, −1, 0.5) m/s over d_m = 3 m from t = 1 s, frozen field at V = 1.5 m/s
  DiscreteGust g;
  g.start_time = 1.0;
  g.length = 3.0;
  g.amplitude_I = Vector3d(2.0, -1.0, 0.5);
  const double V = 1.5, ramp = 3.0 / 1.5;  // s
  // THEN v = (V_m/2)(1 − cos(π x/d_m)), x = V (t − 1): 0 before, V_m/2 half way, V_m after
  EXPECT_EQ(GustVelocity(g, V, 0.999), Vector3d::Zero());
  for (const double f : {0.1, 0.25, 0.5, 0.9}) {
    const Vector3d expected = 0.5 * (1.0 - std::cos(M_PI * f)) * g.amplitude_I;
    EXPECT_LT((GustVelocity(g, V, 1.0 + f * ramp) - expected).norm(), 1e-14);
  }
  EXPECT_EQ(GustVelocity(g, V, 1.0 + ramp + 100.0), g.amplitude_I);  // the standard's gust stays
  // WITH a hold time: full for 0.5 s, then the mirror image back to 0
  g.hold_time = 0.5;
  EXPECT_EQ(GustVelocity(g, V, 1.0 + ramp + 0.4), g.amplitude_I);
  const double down_start = 1.0 + ramp + 0.5;
  EXPECT_LT((GustVelocity(g, V, down_start + 0.5 * ramp) - 0.5 * g.amplitude_I).norm(), 1e-14);
  EXPECT_LT(GustVelocity(g, V, down_start + ramp + 1e-9).norm(), 1e-14);
}

// Sample statistics of one Dryden component over a long run: variance and autocorrelation at lags.
struct ComponentStats {
  double variance = 0.0;
  std::vector<double> autocorrelation;  // at the requested lags, normalised by the true σ²
};

TEST(Wind, DrydenVarianceAndCorrelationMatchTheSpectrum) {
  // GIVEN turbulence with σ = (1.2, 0.8, 0.5) m/s, L = (10, 15, 4) m at V = 10 m/s (time
  // constants T = 1, 1.5, 0.4 s), sampled at the control rate for 5000 s
  DrydenParams p;
  p.sigma = Vector3d(1.2, 0.8, 0.5);
  p.length_scale = Vector3d(10.0, 15.0, 4.0);
  p.seed = 12345;
  const double V = 10.0, h = 0.005;
  const long n = 1000000;
  const Vector3d T = *p.length_scale / V;
  DrydenTurbulence turb(p, V, h, Matrix3d::Identity());
  const std::vector<int> lag_steps = {1, 40, 200, 400};  // 5 ms .. 2 s
  const int max_lag = 400;
  std::vector<Vector3d> ring(max_lag + 1);
  Vector3d sum_sq = Vector3d::Zero();
  std::vector<Vector3d> sum_lag(lag_steps.size(), Vector3d::Zero());
  for (long k = 0; k < n + max_lag; ++k) {
    const Vector3d x = turb.CurrentUvw();
    ring[k % (max_lag + 1)] = x;
    if (k >= max_lag) {
      const Vector3d& x0 = ring[(k - max_lag) % (max_lag + 1)];
      sum_sq += x0.cwiseAbs2();
      for (std::size_t j = 0; j < lag_steps.size(); ++j)
        sum_lag[j] += x0.cwiseProduct(ring[(k - max_lag + lag_steps[j]) % (max_lag + 1)]);
    }
    turb.Step();
  }
  // THEN the variance is σ² and the autocorrelation R(τ)/σ² is e^{−τ/T} (u) and
  // e^{−τ/T}(1 − τ/(2T)) (v, w), each within 4 standard errors. For a Gaussian process with
  // correlation ρ(τ), the sample variance over T_total has relative variance 2 ∫ρ² dτ / T_total
  // (∫ over all τ: T for u, 5T/8 for v, w), and Bartlett's formula bounds the variance of the
  // normalised autocorrelation estimates by the same; se = √(2T/T_total) bounds both (u: 2 %).
  const double total = static_cast<double>(n) * h;
  for (int axis = 0; axis < 3; ++axis) {
    const double sigma2 = (*p.sigma)[axis] * (*p.sigma)[axis];
    const double se = std::sqrt(2.0 * T[axis] / total);
    EXPECT_NEAR(sum_sq[axis] / n / sigma2, 1.0, 4.0 * se) << "axis " << axis;
    for (std::size_t j = 0; j < lag_steps.size(); ++j) {
      const double tau = lag_steps[j] * h, a = tau / T[axis];
      const double rho = axis == 0 ? std::exp(-a) : std::exp(-a) * (1.0 - 0.5 * a);
      EXPECT_NEAR(sum_lag[j][axis] / n / sigma2, rho, 4.0 * se) << "axis " << axis << ", lag " << tau << " s";
    }
  }
}

TEST(Wind, DrydenAxesFollowTheMeanWindAndTheSeed) {
  // GIVEN the same turbulence with a mean wind from the south-west (blowing north-east)
  DrydenParams p;
  p.sigma = Vector3d(1.0, 0.0, 0.0);  // longitudinal only
  p.length_scale = Vector3d(5.0, 5.0, 5.0);
  const Matrix3d R = TurbulenceAxes(Vector3d(1.0, 1.0, 0.0));
  DrydenTurbulence a(p, 2.0, 0.005, R), b(p, 2.0, 0.005, R);
  p.seed = 2;
  DrydenTurbulence c(p, 2.0, 0.005, R);
  for (int k = 0; k < 100; ++k) {
    // THEN u lies along the mean wind (north-east, horizontal) ...
    const Vector3d w = a.current_I();
    EXPECT_NEAR(w.x(), w.y(), 1e-15);
    EXPECT_EQ(w.z(), 0.0);
    // ... the same seed gives the same turbulence, another seed another
    EXPECT_EQ(w, b.current_I());
    if (k > 0) {
      EXPECT_NE(w, c.current_I());
    }
    a.Step();
    b.Step();
    c.Step();
  }
}

// ---- Every wind field (model/wind.h WindField): a new field adds its cases here ----

struct WindFieldCase {
  std::string name;
  double ts;                                  // s, the control period it is advanced at
  Vector3d mean_I;                            // m/s, the field's constant part
  Vector3d sigma, length_scale;               // m/s and m: MIL-F-8785C's closed forms (u, v, w)
  Matrix3d R_I_turb;                          // turbulence axes (u along the mean wind) into I
  double airspeed;                            // m/s, V of the frozen field
  std::function<std::unique_ptr<WindField>()> make;
};

std::vector<WindFieldCase> EveryWindField() {
  std::vector<WindFieldCase> cases;
  // MilSpecWind with Dryden from W20 only: the intensities and scales are the low-altitude forms
  // (h in ft: L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2, σ_w = 0.1 W20,
  // σ_u = σ_v = σ_w/(0.177 + 0.000823 h)^0.4), evaluated here from the standard, not the code.
  const auto mil_spec = [&](const std::string& name, double w20, double height_m, const Vector3d& mean_I,
                            const Vector3d& extra_I) {
    WindParams p;
    p.mean_I = mean_I;
    p.dryden = DrydenParams{};
    p.dryden->wind_speed_20ft = w20;
    p.dryden->height = height_m;
    p.dryden->seed = 77;
    const double h_ft = std::clamp(height_m / 0.3048, 10.0, 1000.0);
    const double base = 0.177 + 0.000823 * h_ft;
    const double L_uv = h_ft / std::pow(base, 1.2) * 0.3048, L_w = h_ft * 0.3048;
    const double s_w = 0.1 * w20, s_uv = s_w / std::pow(base, 0.4);
    const double V = std::max(mean_I.norm(), p.airspeed_floor);
    const Vector3d u = Vector3d(mean_I.x(), mean_I.y(), 0.0).normalized();
    Matrix3d R;
    R.col(0) = u;
    R.col(1) = Vector3d(-u.y(), u.x(), 0.0);  // 90° to the right of u, seen from above (NED)
    R.col(2) = Vector3d::UnitZ();
    cases.push_back({name, 0.005, mean_I + extra_I, Vector3d(s_uv, s_uv, s_w), Vector3d(L_uv, L_uv, L_w), R, V,
                     [p, extra_I] { return std::make_unique<MilSpecWind>(p, extra_I, 0.005); }});
  };
  mil_spec("mil_spec: W20 5 m/s at 10 ft, 20 m/s mean from the south", 5.0, 1.0, Vector3d(20.0, 0.0, 0.0),
           Vector3d::Zero());
  mil_spec("mil_spec: W20 8 m/s at 5 m, 25 m/s mean north-east, a disturbance wind", 8.0, 5.0,
           Vector3d(25.0, 25.0, 0.0) / std::sqrt(2.0), Vector3d(0.5, -0.3, 0.1));
  return cases;
}

/// The lag a (in time constants) at which the v, w autocorrelation e^{−a}(1 − a/2) equals rho.
double VwLagFor(double rho) {
  double lo = 0.0, hi = 2.0;  // e^{−a}(1 − a/2) falls from 1 to 0 on [0, 2]
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::exp(-mid) * (1.0 - 0.5 * mid) > rho ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(WindFieldContract, EachFieldsTurbulenceHasTheMilSpecVarianceAndCorrelationLength) {
  for (const WindFieldCase& c : EveryWindField()) {
    SCOPED_TRACE(c.name);
    // GIVEN the field advanced at its control rate for 20,000 s and read at each control instant
    const std::unique_ptr<WindField> field = c.make();
    const Vector3d T = c.length_scale / c.airspeed;  // s, time constants of the frozen field
    Eigen::Vector3i lag;
    for (int i = 0; i < 3; ++i) lag[i] = static_cast<int>(std::lround(T[i] / c.ts));  // one time constant
    const int ring_size = lag.maxCoeff() + 1;
    const long n = std::lround(20000.0 / c.ts);
    std::vector<Vector3d> ring(static_cast<std::size_t>(ring_size));
    Vector3d sum = Vector3d::Zero(), sum_sq = Vector3d::Zero(), sum_lag = Vector3d::Zero();
    long counted = 0;
    for (long k = 0; k < n; ++k) {
      field->Advance(k);
      const double t = static_cast<double>(k) * c.ts;
      const Vector3d uvw = c.R_I_turb.transpose() * (field->VelocityAt(t, Vector3d(1.0, -2.0, -1.0)) - c.mean_I);
      ring[static_cast<std::size_t>(k % ring_size)] = uvw;
      sum += uvw;
      sum_sq += uvw.cwiseAbs2();
      if (k >= ring_size) {
        for (int i = 0; i < 3; ++i) sum_lag[i] += uvw[i] * ring[static_cast<std::size_t>((k - lag[i]) % ring_size)][i];
        ++counted;
      }
    }
    // THEN, about the known mean, each component's variance is σ² and its autocorrelation one
    // time constant later gives back L = V T: for u, ρ = e^{−a}; for v, w, ρ = e^{−a}(1 − a/2).
    // Tolerance: 4 standard errors, se = √(2T/T_total) for the normalised variance and
    // autocorrelation (Bartlett); through L's dependence on ρ, δL/L = δρ / (ρ a |d ln ρ/da|).
    const double samples = static_cast<double>(n), pairs = static_cast<double>(counted);
    const double total = samples * c.ts;
    for (int i = 0; i < 3; ++i) {
      const double sigma2 = c.sigma[i] * c.sigma[i];
      const double se = std::sqrt(2.0 * T[i] / total);
      EXPECT_NEAR(sum[i] / samples, 0.0, 4.0 * c.sigma[i] * std::sqrt(2.0 * T[i] / total)) << "mean, axis " << i;
      EXPECT_NEAR(sum_sq[i] / samples / sigma2, 1.0, 4.0 * se) << "variance, axis " << i;
      const double rho = sum_lag[i] / pairs / sigma2;
      const double tau = lag[i] * c.ts;
      const double a = i == 0 ? -std::log(rho) : VwLagFor(rho);
      const double L = c.airspeed * tau / a;
      const double a0 = tau / T[i];
      const double dlnrho = i == 0 ? 1.0 : 1.0 + 0.5 / (1.0 - 0.5 * a0);  // |d ln ρ / da| at a0
      const double rho0 = i == 0 ? std::exp(-a0) : std::exp(-a0) * (1.0 - 0.5 * a0);
      EXPECT_NEAR(L / c.length_scale[i], 1.0, 4.0 * se / (rho0 * a0 * dlnrho)) << "correlation length, axis " << i;
    }
  }
}

TEST(WindFieldContract, EachFieldIsContinuousAcrossAndInsideItsPeriods) {
  for (const WindFieldCase& c : EveryWindField()) {
    SCOPED_TRACE(c.name);
    // GIVEN the field read over each period [t_k, t_k+1], then advanced and read at t_k+1 again
    const std::unique_ptr<WindField> field = c.make();
    field->Advance(0);
    constexpr double kRoundOff = 1e-12;  // m/s: the interpolation's arithmetic
    for (long k = 1; k < 2000; ++k) {
      const double t = static_cast<double>(k) * c.ts;
      const Vector3d start = field->VelocityAt(t - c.ts, Vector3d::Zero());
      const Vector3d mid = field->VelocityAt(t - 0.5 * c.ts, Vector3d::Zero());
      const Vector3d end = field->VelocityAt(t, Vector3d::Zero());
      field->Advance(k);
      const Vector3d next = field->VelocityAt(t, Vector3d::Zero());
      // THEN it does not jump at the period boundary (CVODE integrates through it), and inside a
      // period it lies between its ends, component by component
      EXPECT_LT((next - end).norm(), kRoundOff) << "t = " << t;
      for (int i = 0; i < 3; ++i)
        EXPECT_LE(mid[i], std::max(start[i], end[i]) + kRoundOff) << "t = " << t << ", axis " << i;
      for (int i = 0; i < 3; ++i)
        EXPECT_GE(mid[i], std::min(start[i], end[i]) - kRoundOff) << "t = " << t << ", axis " << i;
    }
  }
}

}  // namespace
}  // namespace mambosim
