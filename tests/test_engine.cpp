// The CVODE engine against closed forms and against itself at tight tolerances (docs/design.md §3, §10).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include <mambosim/sim/engine.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
using testing::LoadShipped;
using testing::MamboParams;
using testing::ConstantCommand;

SimOptions TightOptions(double duration) {
  SimOptions o;
  o.duration = duration;
  o.integration.cvode.rtol = 1e-12;
  o.integration.cvode.atol = 1e-12;
  o.termination.ground_z.reset();
  o.termination.max_position = 1e6;  // open-loop falls are long
  o.termination.max_speed = 1e6;
  return o;
}

TEST(Engine, FreeFallAtMinimumCommandMatchesClosedForm) {
  // GIVEN the Mambo level at rest, lag off, all rotors at the minimum command (10)
  VehicleParams v = MamboParams();
  v.motor_time_constant = 0.0;
  ConstantCommand ctrl(v, Vector4d::Constant(v.command_min));
  const HoverReference ref(Vector3d(0, 0, -10), 0.0);
  State x0;
  x0.p_I = Vector3d(0, 0, -10);
  // WHEN it falls for 1 s
  const SimResult r = Simulate(v, ctrl, ref, x0, TightOptions(1.0));
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  // THEN z(t) = z0 + ½ (g − 4 b c cmd_min / m) t², nothing else moves.
  const double a = v.gravity - 4 * v.thrust_coefficient * v.command_to_speed_sq * v.command_min / v.mass;
  // Each of the 200 restarts (order 1, rtol = 1e-12 on |z| ≈ 10 m) leaves ~1e-11 m: 200 × 1e-11 × 5.
  constexpr double kTol = 1e-8;
  for (const Sample& s : r.log) {
    EXPECT_NEAR(s.x.p_I.z(), -10.0 + 0.5 * a * s.t * s.t, kTol) << "t = " << s.t;
    EXPECT_NEAR(s.x.v_I.z(), a * s.t, kTol);
    EXPECT_LT(s.x.p_I.head<2>().norm() + s.x.w_B.norm(), kTol);
  }
}

TEST(Engine, TorqueFreeTumblingConservesMomentumAndEnergy) {
  // GIVEN rotors off (command 0 allowed) and a body spinning about all three axes
  VehicleParams v = MamboParams();
  v.motor_time_constant = 0.0;
  v.command_min = 0.0;
  ConstantCommand ctrl(v, Vector4d::Zero());
  const HoverReference ref(Vector3d::Zero(), 0.0);
  State x0;
  x0.w_B = Vector3d(3.0, -5.0, 8.0);  // near the unstable intermediate axis too: a real tumble
  SimOptions o = TightOptions(5.0);
  // The Mambo's principal-axes inertia, and the same body with axes rotated off B's (products of
  // inertia: the model's general 3×3 solve instead of its per-axis division).
  const Matrix3d J_principal = v.inertia;
  const Matrix3d R_tilt = Eigen::AngleAxisd(0.4, Vector3d(1.0, 2.0, -1.0).normalized()).toRotationMatrix();
  // WHEN it tumbles for 5 s (kReinit renormalises q each period; kContinue does not need to)
  for (const Matrix3d& J_body : {J_principal, Matrix3d(R_tilt * J_principal * R_tilt.transpose())})
  for (CvodeRestart restart : {CvodeRestart::kReinit, CvodeRestart::kContinue}) {
    v.inertia = J_body;
    o.integration.cvode.restart = restart;
    const SimResult r = Simulate(v, ctrl, ref, x0, o);
    ASSERT_EQ(r.status, RunStatus::kCompleted);
    const Matrix3d& J = v.inertia;
    const Vector3d h0 = x0.q_IB * (J * x0.w_B);  // angular momentum in I
    const double e0 = 0.5 * x0.w_B.dot(J * x0.w_B);
    // THEN the inertial angular momentum vector and the rotational energy stay put, to a bound
    // set by the tolerances (rtol 1e-12 over ~5000 steps of |w| ~ 10 rad/s).
    constexpr double kRelTol = 1e-8;
    double max_h = 0.0, max_e = 0.0, max_dw = 0.0;
    for (const Sample& s : r.log) {
      const Vector3d h = s.x.q_IB * (J * s.x.w_B);
      max_h = std::max(max_h, (h - h0).norm() / h0.norm());
      max_e = std::max(max_e, std::abs(0.5 * s.x.w_B.dot(J * s.x.w_B) - e0) / e0);
      max_dw = std::max(max_dw, (s.x.w_B - x0.w_B).norm());
    }
    EXPECT_LT(max_h, kRelTol);
    EXPECT_LT(max_e, kRelTol);
    // The body really tumbled (the rates changed a lot).
    EXPECT_GT(max_dw, 1.0);
  }
}

TEST(Engine, MotorLagIsFirstOrder) {
  // GIVEN rotors at hover speed, command stepped to 400 at t = 0
  VehicleParams v = MamboParams();
  ConstantCommand ctrl(v, Vector4d::Constant(400.0));
  const HoverReference ref(Vector3d(0, 0, -10), 0.0);
  State x0;
  x0.p_I = Vector3d(0, 0, -10);
  const double w0 = Hover(v).rotor_speed;
  x0.rotor_speed.setConstant(w0);
  const SimResult r = Simulate(v, ctrl, ref, x0, TightOptions(0.1));
  const double w_inf = std::sqrt(v.command_to_speed_sq * 400.0);
  for (const Sample& s : r.log) {
    const double expected = w_inf + (w0 - w_inf) * std::exp(-s.t / v.motor_time_constant);
    EXPECT_NEAR(s.x.rotor_speed[0], expected, 1e-7 * w_inf);
  }
}

// Position difference between two runs of the same scenario, max over time.
double MaxPositionGap(const SimResult& a, const SimResult& b) {
  EXPECT_EQ(a.log.size(), b.log.size());
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.log.size(), b.log.size()); ++i) {
    gap = std::max(gap, (a.log[i].x.p_I - b.log[i].x.p_I).norm());
  }
  return gap;
}

// The same run as a reference: re-initialised every period (each period then a smooth
// initial-value problem) at rtol = atol = 1e-11.
ScenarioConfig TightReference(ScenarioConfig c) {
  c.sim.integration.cvode.rtol = 1e-11;
  c.sim.integration.cvode.atol = 1e-11;
  c.sim.integration.cvode.restart = CvodeRestart::kReinit;
  return c;
}

class EngineAccuracy : public ::testing::TestWithParam<std::string> {};

TEST_P(EngineAccuracy, DefaultTolerancesAgreeWithTightReference) {
  // GIVEN the closed-loop benchmark with the default integrator settings (Adams, continue across
  // the input jumps, rtol 1e-6, atol 1e-8) and the same run re-initialised every period (each
  // period then a smooth initial-value problem) at rtol = atol = 1e-11, with BDF and with Adams
  ScenarioConfig c = LoadShipped("paper_lemniscate", GetParam());
  const RunResult nominal = RunScenario(c);
  ScenarioConfig tight = TightReference(c);
  const RunResult tight_adams = RunScenario(tight);
  tight.sim.integration.cvode.method = CvodeMethod::kBdf;
  const RunResult tight_bdf = RunScenario(tight);
  ScenarioConfig bdf = c;
  bdf.sim.integration.cvode.method = CvodeMethod::kBdf;
  const RunResult nominal_bdf = RunScenario(bdf);
  ScenarioConfig reinit = c;
  reinit.sim.integration.cvode.restart = CvodeRestart::kReinit;
  const RunResult nominal_reinit = RunScenario(reinit);
  for (const RunResult* r : {&nominal, &tight_adams, &tight_bdf, &nominal_bdf, &nominal_reinit}) {
    ASSERT_EQ(r->report.status, RunStatus::kCompleted);
  }
  // THEN tight Adams and tight BDF agree to ~1e-8 m (two independent integrators),
  constexpr double kTightGap = 1e-7;
  EXPECT_LT(MaxPositionGap(tight_adams.sim, tight_bdf.sim), kTightGap);
  // and every default-tolerance run stays within 1 mm of the tight reference over 25 s of
  // closed-loop flight (the stated engine accuracy bound, docs/performance.md),
  constexpr double kDefaultGap = 1e-3;
  const double gap_adams = MaxPositionGap(nominal.sim, tight_bdf.sim);
  const double gap_bdf = MaxPositionGap(nominal_bdf.sim, tight_bdf.sim);
  const double gap_reinit = MaxPositionGap(nominal_reinit.sim, tight_bdf.sim);
  EXPECT_LT(gap_adams, kDefaultGap);
  EXPECT_LT(gap_bdf, kDefaultGap);
  EXPECT_LT(gap_reinit, kDefaultGap);
  RecordProperty("gap_adams_m", std::to_string(gap_adams));
  RecordProperty("gap_bdf_m", std::to_string(gap_bdf));
  RecordProperty("gap_reinit_m", std::to_string(gap_reinit));
  std::printf("max |Δp| vs tight BDF: adams %.3g m, bdf %.3g m, adams+reinit %.3g m; tight adams-bdf %.3g m\n",
              gap_adams, gap_bdf, gap_reinit, MaxPositionGap(tight_adams.sim, tight_bdf.sim));
  // and the metric users read agrees to far better than the regression tolerances.
  EXPECT_NEAR(nominal.report.metrics.rmse_position_3d, tight_bdf.report.metrics.rmse_position_3d, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Controllers, EngineAccuracy, ::testing::Values("pid", "tgelqr"));

TEST(Engine, TheSmallestShippedMetricIsIntegrationAccurate) {
  // GIVEN the most integration-sensitive figure of the paper table (docs/paper.md): TG-ELQR with integral
  // action on the yawing circle, ~9 µm RMSE (restarting CVODE for quaternion drift once made
  // it 0.46 mm of integration error)
  const ScenarioConfig c = LoadShipped("circle_yaw", "tgelqr_integral");
  const RunResult nominal = RunScenario(c);
  const RunResult reference = RunScenario(TightReference(c));
  ASSERT_EQ(nominal.report.status, RunStatus::kCompleted);
  ASSERT_EQ(reference.report.status, RunStatus::kCompleted);
  // THEN the default integrator's RMSE is the tight one's to within 10 % (measured: 4.3 %).
  const double tight_rmse = reference.report.metrics.rmse_position_3d;
  EXPECT_LT(tight_rmse, 2e-5);
  EXPECT_NEAR(nominal.report.metrics.rmse_position_3d, tight_rmse, 0.1 * tight_rmse);
}

TEST(Engine, DeterministicBitForBit) {
  ScenarioConfig c = LoadShipped("paper_lemniscate");
  c.sim.sensing.truth.position_noise = 0.01;  // seeded noise: still deterministic
  const RunResult a = RunScenario(c);
  const RunResult b = RunScenario(c);
  EXPECT_EQ(TimeseriesCsv(a.sim.log, 1), TimeseriesCsv(b.sim.log, 1));
}

TEST(Engine, DivergenceAndCrashAreStatuses) {
  // A hard-over roll command flips the vehicle: it leaves the rate bound (diverged) or hits the
  // ground (crashed); either way the log up to that point stays valid.
  VehicleParams v = MamboParams();
  ConstantCommand flip(v, Vector4d(500, 10, 10, 500));
  const HoverReference ref(Vector3d(0, 0, -1), 0.0);
  State x0;
  x0.p_I = Vector3d(0, 0, -1);
  SimOptions o;
  o.duration = 5.0;
  o.termination.max_rate = 20.0;
  const SimResult r = Simulate(v, flip, ref, x0, o);
  EXPECT_EQ(r.status, RunStatus::kDiverged);
  EXPECT_NE(r.message.find("|w|"), std::string::npos);
  EXPECT_LT(r.end_time, 5.0);
  EXPECT_GT(r.log.back().x.w_B.norm(), 20.0);

  ConstantCommand idle(v, Vector4d::Constant(v.command_min));
  o.termination.max_rate = 200.0;
  const SimResult fall = Simulate(v, idle, ref, x0, o);
  EXPECT_EQ(fall.status, RunStatus::kCrashed);
  EXPECT_GT(fall.log.back().x.p_I.z(), 0.0);
  EXPECT_NEAR(fall.end_time, std::sqrt(2.0 / 9.4), 0.05);  // ~0.46 s to fall 1 m at ≈ 9.4 m/s²
}

TEST(Engine, AnInitialStateOutOfBoundsEndsTheRunAtZero) {
  ScenarioConfig c = LoadShipped("hover", "", {"reference.position=[0, 0, 0.5]"});  // below ground
  const RunResult r = RunScenario(c);
  EXPECT_EQ(r.report.status, RunStatus::kCrashed);
  EXPECT_EQ(r.sim.end_time, 0.0);
  ASSERT_EQ(r.sim.log.size(), 1u);
  EXPECT_NE(r.report.message.find("initial state"), std::string::npos);
}

TEST(Engine, EmptyMetricsWindowIsNotPerfectTracking) {
  // GIVEN a run that crashes before the evaluation window starts
  ScenarioConfig c = LoadShipped("hover", "", {"initial_state.velocity_offset=[0, 0, 5]", "metrics.start=1"});
  const RunResult r = RunScenario(c);
  ASSERT_EQ(r.report.status, RunStatus::kCrashed);
  // THEN no sample is inside and the metrics are NaN (null in metrics.json), not 0.
  EXPECT_EQ(r.report.metrics.samples, 0);
  EXPECT_TRUE(std::isnan(r.report.metrics.rmse_position_3d));
  EXPECT_NE(MetricsJson(r.report).find("\"rmse_position_3d_m\": null"), std::string::npos);
}

TEST(Engine, DecimatedCsvKeepsTheLastSample) {
  ScenarioConfig c = LoadShipped("hover", "", {"duration=1"});
  const RunResult r = RunScenario(c);
  const std::string csv = TimeseriesCsv(r.sim.log, 7);  // 201 samples: rows 0, 7, ..., 196, and 200
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  EXPECT_EQ(rows, 200 / 7 + 1 + 1);
  const auto last_line = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_EQ(last_line.substr(0, 2), "1,");
}

TEST(Engine, StaticMotorMapLogsTheInitialRotorSpeeds) {
  ScenarioConfig c = LoadShipped("hover", "", {"vehicle.motor_time_constant=0", "duration=0.1"});
  const RunResult r = RunScenario(c);
  EXPECT_NEAR(r.sim.log.front().x.rotor_speed[0], 1809.27, 0.01);
}

TEST(Engine, IntegratorFailureIsAStatus) {
  // A step budget of 1 per period cannot reach the stop time: CV_TOO_MUCH_WORK → integrator_failed.
  ScenarioConfig c = LoadShipped("paper_lemniscate");
  c.sim.integration.cvode.max_steps = 1;
  c.sim.integration.cvode.initial_step_hint = false;
  const RunResult r = RunScenario(c);
  EXPECT_EQ(r.report.status, RunStatus::kIntegratorFailed);
  EXPECT_NE(r.report.message.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.report.message;
  EXPECT_FALSE(r.sim.log.empty());
}

}  // namespace
}  // namespace mambosim
