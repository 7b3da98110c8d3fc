// Wind (docs/design.md §11): the MIL-F-8785C discrete gust and low-altitude Dryden forms against
// their closed forms, Dryden turbulence statistics against its spectrum, and the wind in closed loop.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include <mambosim/model/wind.h>
#include <mambosim/sim/engine.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
using testing::LoadShipped;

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

TEST(Wind, ASteadyWindTiltsTheHoveringPidIntoItAsTheClosedForm) {
  // GIVEN the PID hovering in a steady 2 m/s wind towards +x (from the south) with linear drag
  const double c = 0.02, w = 2.0;
  const RunResult r = RunScenario(LoadShipped(
      "hover", "pid", {"duration=20", fmt::format("disturbance.drag_coefficient={}", c), "wind.mean=[2, 0, 0]"}));
  ASSERT_EQ(r.report.status, RunStatus::kCompleted);
  // THEN at rest the thrust's horizontal part balances the drag c w: the thrust axis tilts back
  // into the wind by θ with tan θ = c w/(m g) (nose up, pitch > 0) ...
  const VehicleParams v = testing::MamboParams();
  const double theta = std::atan(c * w / (v.mass * v.gravity));
  const Sample& last = r.sim.log.back();
  // 20 s is many time constants of the PID's slowest (xy) mode: settled to < 1e-4 rad.
  constexpr double kSettledTol = 1e-4;
  EXPECT_NEAR(EulerZyxFromQuaternion(last.x.q_IB).y(), theta, kSettledTol);
  EXPECT_LT(last.x.v_I.norm(), 1e-4);
  // ... and the logged wind is the configured one.
  EXPECT_EQ(last.wind_I, Vector3d(2.0, 0.0, 0.0));
  // The same constant wind given as disturbance.wind is the same flight bit for bit.
  const RunResult legacy = RunScenario(LoadShipped(
      "hover", "pid", {"duration=20", fmt::format("disturbance.drag_coefficient={}", c), "disturbance.wind=[2, 0, 0]"}));
  EXPECT_EQ(TimeseriesCsv(r.sim.log, 1), TimeseriesCsv(legacy.sim.log, 1));
}

TEST(Wind, GustsAndTurbulencePushTheVehicleAndAreLogged) {
  // GIVEN TG-ELQR hovering through a 1.5 m/s gust and light Dryden turbulence, with body drag
  const ScenarioConfig cfg = LoadShipped(
      "hover", "tgelqr",
      {"duration=10", "disturbance.drag_coefficient=0.02",
       "wind={gust: {start_time: 2, length: 1, amplitude: [0, 1.5, 0]}, dryden: {wind_speed_20ft: 3, seed: 9}}"});
  const RunResult r = RunScenario(cfg);
  ASSERT_EQ(r.report.status, RunStatus::kCompleted);
  // THEN the logged wind is gust + turbulence (σ_w = 0.3 m/s), the vehicle is pushed along y
  // by the gust and recovers, and the CSV carries the wind columns.
  double max_y = 0.0, max_w = 0.0;
  for (const Sample& s : r.sim.log) {
    if (s.t > 2.0) max_y = std::max(max_y, s.x.p_I.y());
    max_w = std::max(max_w, std::abs(s.wind_I.z()));
  }
  EXPECT_GT(max_y, 0.005);
  EXPECT_GT(max_w, 0.05);
  EXPECT_LT(max_w, 6 * 0.3);
  const std::string csv = TimeseriesCsv(r.sim.log, 1, TimeseriesFormat::kCsv, OutputColumns(cfg));
  EXPECT_NE(csv.substr(0, csv.find('\n')).find(",ex,ey,ez,wind_x,wind_y,wind_z"), std::string::npos);
  // Deterministic for the seed, and the resolved configuration reproduces it.
  const std::string yaml = ResolvedYaml(cfg);
  EXPECT_NE(yaml.find("dryden:"), std::string::npos);
  EXPECT_EQ(TimeseriesCsv(RunScenario(cfg).sim.log, 1), TimeseriesCsv(r.sim.log, 1));
}

TEST(Wind, ConfigurationErrors) {
  auto message = [](const std::vector<std::string>& sets) {
    try {
      LoadShipped("hover", "", sets);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // A wind that nothing couples to the vehicle is an error, whichever way it is given.
  EXPECT_NE(message({"wind.mean=[1, 0, 0]"}).find("nothing couples the wind"), std::string::npos);
  EXPECT_NE(message({"disturbance.wind=[1, 0, 0]"}).find("disturbance.wind: nothing couples"), std::string::npos);
  // Dryden needs W20 or explicit σ and L; the constant wind is given once.
  EXPECT_NE(message({"disturbance.drag_coefficient=0.01", "wind.dryden.seed=3"}).find("give wind_speed_20ft"),
            std::string::npos);
  EXPECT_NE(message({"disturbance.drag_coefficient=0.01", "wind.mean=[1, 0, 0]", "disturbance.wind=[1, 0, 0]"})
                .find("give the constant wind once"),
            std::string::npos);
  EXPECT_NE(message({"disturbance.drag_coefficient=0.01", "wind.gust={start_time: 1, length: -1, amplitude: [1, 0, 0]}"}).find("wind.gust.length"),
            std::string::npos);
  // Nominal scenarios: no wind section, no wind columns.
  EXPECT_EQ(ResolvedYaml(LoadShipped("paper_lemniscate")).find("wind:\n"), std::string::npos);
  EXPECT_EQ(TimeseriesColumns(OutputColumns(LoadShipped("paper_lemniscate"))).size(), 42u);
}

}  // namespace
}  // namespace mambosim
