// Sensors and the estimators against closed forms and statistics with bounds (docs/design.md §11).
// Statistical tolerances are 4σ of the estimator of the checked quantity (a false failure about
// once in 16,000 runs per check), with fixed seeds: the runs are deterministic.
#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include <mambosim/math/random.h>
#include <mambosim/math/so3.h>
#include <mambosim/sense/estimator.h>
#include <mambosim/sense/sensors.h>
#include "test_helpers.h"

namespace mambosim {
namespace {

TEST(NormalRandom, Normal3DrawsZThenYThenXWhateverTheCompiler) {
  // The sensors' noise and the sensor: section's noise draw three at a time; the order is fixed
  // in code (GCC's former right-to-left argument order), so a seeded run is the same with Clang.
  NormalRandom a(7), b(7);
  const Vector3d v = a.Normal3();
  const double first = b.Normal(), second = b.Normal(), third = b.Normal();
  EXPECT_EQ(v.z(), first);
  EXPECT_EQ(v.y(), second);
  EXPECT_EQ(v.x(), third);
}
using testing::LoadShipped;
using testing::MamboParams;

constexpr double kTs = 0.005;   // s, the control period
constexpr double kG = 9.81;     // m/s²
constexpr double kAlgebraTol = 1e-12;  // round-off of a few operations on O(10) values
constexpr double kSigmas = 4.0;        // statistical bound, see the file comment
constexpr double kSettledHeightTol = 0.01;  // m, a settled sonar hold: the sonar's 1σ per sample

// All sensors ideal: no noise, no bias, no delay, no limits (each test turns on what it checks).
SensorSuiteParams IdealSensors() { return SensorSuiteParams{}; }

State HoverAt(double z) {
  State x;
  x.p_I = Vector3d(0.0, 0.0, z);
  return x;
}

struct Moments {
  Vector3d mean = Vector3d::Zero(), std = Vector3d::Zero();
};
Moments Of(const std::vector<Vector3d>& v) {
  Moments m;
  for (const auto& x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  for (const auto& x : v) m.std += (x - m.mean).cwiseAbs2();
  m.std = (m.std / static_cast<double>(v.size() - 1)).cwiseSqrt();
  return m;
}

TEST(Accelerometer, ReadsMinusGravityLevelAtRestAndZeroInFreeFall) {
  // GIVEN the Mambo at rest, level and tilted (specific force f_B = R_IBᵀ (a_I − g e3))
  const VehicleParams v = MamboParams();
  EXPECT_NEAR((SpecificForce(Quaterniond::Identity(), Vector3d::Zero(), kG) - Vector3d(0, 0, -kG)).norm(), 0.0, kAlgebraTol);
  const Quaterniond tilted = QuaternionFromEulerZyx(0.3, -0.2, 1.0);
  const Vector3d f_tilted = SpecificForce(tilted, Vector3d::Zero(), kG);
  EXPECT_NEAR((f_tilted - tilted.conjugate() * Vector3d(0, 0, -kG)).norm(), 0.0, kAlgebraTol);
  // WHEN the plant derivative gives the acceleration: rotors stopped (lag on, ω = 0) is free fall
  State x = HoverAt(-1.0);
  x.q_IB = tilted;
  x.w_B = Vector3d(0.5, -0.3, 0.2);
  VehicleParams lagged = v;
  lagged.motor_time_constant = 0.015;
  const Vector3d a_fall = CalcTimeDerivatives(lagged, x, Vector4d::Constant(v.command_min)).v_I_dot;
  SensorSuite sensors(IdealSensors(), kTs, v.gravity, 0.0);
  const SensorReadings r = sensors.Sample(0, x, a_fall);
  // THEN the accelerometer reads 0 in free fall, whatever the attitude and rates
  ASSERT_TRUE(r.accel_valid);
  EXPECT_NEAR(r.accel_B.norm(), 0.0, kAlgebraTol);
  // AND at hover trim (thrust = weight) it reads −g e3 in B
  State hover = HoverAt(-1.0);
  hover.rotor_speed.setConstant(Hover(v).rotor_speed);
  const Vector3d a_hover = CalcTimeDerivatives(lagged, hover, Vector4d::Constant(Hover(v).command)).v_I_dot;
  SensorSuite s2(IdealSensors(), kTs, v.gravity, 0.0);
  EXPECT_NEAR((s2.Sample(0, hover, a_hover).accel_B - Vector3d(0, 0, -v.gravity)).norm(), 0.0, 1e-9);
}

TEST(Gyro, WhiteNoiseAndConstantBiasMatchTheirConfiguration) {
  // GIVEN a gyro with noise density N at 200 Hz and a constant bias b, the body turning steadily
  SensorSuiteParams p = IdealSensors();
  p.gyro.noise_density = 5e-4;          // (rad/s)/√Hz → σ = N √200 = 7.07e-3 rad/s
  p.gyro.bias = Vector3d(0.01, -0.02, 0.005);
  p.seed = 7;
  SensorSuite sensors(p, kTs, kG, 0.0);
  State x = HoverAt(-1.0);
  x.w_B = Vector3d(0.1, 0.2, -0.3);
  const int n = 20000;
  std::vector<Vector3d> readings;
  for (long k = 0; k < n; ++k) readings.push_back(sensors.Sample(k, x, Vector3d::Zero()).gyro_B - x.w_B);
  // THEN the readings' mean is the bias (within 4σ/√n) and their spread σ = N √rate (the sample
  // standard deviation's own σ is σ/√(2n))
  const Moments m = Of(readings);
  const double sigma = p.gyro.noise_density * std::sqrt(p.gyro.rate);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.mean[i], p.gyro.bias[i], kSigmas * sigma / std::sqrt(n)) << i;
    EXPECT_NEAR(m.std[i], sigma, kSigmas * sigma / std::sqrt(2.0 * n)) << i;
  }
}

TEST(Accelerometer, BiasRandomWalkGrowsAsItsDensitySays) {
  // GIVEN an accelerometer whose only error is a bias random walk of density rw (no white noise)
  SensorSuiteParams p = IdealSensors();
  p.accelerometer.bias_random_walk = 0.01;  // (m/s²)/√s
  p.seed = 11;
  SensorSuite sensors(p, kTs, kG, 0.0);
  const State x = HoverAt(-1.0);
  const Vector3d a_I(0.0, 0.0, 0.0);
  // WHEN read over 100 s
  const int n = 20000;
  std::vector<Vector3d> steps;
  Vector3d previous = sensors.Sample(0, x, a_I).accel_B;
  for (long k = 1; k < n; ++k) {
    const Vector3d now = sensors.Sample(k, x, a_I).accel_B;
    steps.push_back(now - previous);
    previous = now;
  }
  // THEN its increments are white with σ = rw/√rate per sample
  const Moments m = Of(steps);
  const double sigma = p.accelerometer.bias_random_walk / std::sqrt(p.accelerometer.rate);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.mean[i], 0.0, kSigmas * sigma / std::sqrt(n)) << i;
    EXPECT_NEAR(m.std[i], sigma, kSigmas * sigma / std::sqrt(2.0 * n)) << i;
  }
}

TEST(Sensors, DelayOfNPeriodsShiftsTheReadingByNTs) {
  // GIVEN noise-free sensors delayed by n control periods, and a state changing every step
  for (const int n : {0, 1, 3}) {
    SensorSuiteParams p = IdealSensors();
    p.gyro.delay_steps = n;
    p.barometer.delay_steps = n;
    p.sonar.delay_steps = n;
    SensorSuite sensors(p, kTs, kG, 0.0);
    auto truth = [](long k) {
      State x = HoverAt(-1.0 - 0.01 * static_cast<double>(k));
      x.w_B = Vector3d(0.001 * static_cast<double>(k), 0.0, 0.0);
      return x;
    };
    for (long k = 0; k < 50; ++k) {
      const SensorReadings r = sensors.Sample(k, truth(k), Vector3d::Zero());
      // THEN nothing has arrived before step n, and from then the reading is the state at t − n Ts
      if (k < n) {
        EXPECT_FALSE(r.gyro_valid) << k;
        EXPECT_FALSE(r.baro_valid) << k;
        continue;
      }
      ASSERT_TRUE(r.gyro_valid && r.gyro_fresh && r.baro_valid && r.sonar_valid) << k;
      EXPECT_EQ(r.gyro_B.x(), truth(k - n).w_B.x()) << "n = " << n << ", k = " << k;
      EXPECT_EQ(r.baro_altitude, -truth(k - n).p_I.z());
      EXPECT_NEAR(r.sonar_range, -truth(k - n).p_I.z(), kAlgebraTol);
    }
  }
}

TEST(Sensors, SlowSensorsReadAtTheirRateOnTheControlGrid) {
  // GIVEN the 60 Hz optical flow and a 25 Hz sonar on the 200 Hz control grid
  SensorSuiteParams p = IdealSensors();
  p.optical_flow.rate = 60.0;
  p.sonar.rate = 25.0;
  SensorSuite sensors(p, kTs, kG, 0.0);
  int flow = 0, sonar = 0;
  // WHEN read for 10 s
  for (long k = 0; k < 2000; ++k) {
    const SensorReadings r = sensors.Sample(k, HoverAt(-1.0), Vector3d::Zero());
    flow += r.flow_fresh ? 1 : 0;
    sonar += r.sonar_fresh ? 1 : 0;
  }
  // THEN exactly rate × 10 s fresh readings arrived (ticks at n/rate, taken at the next t_k)
  EXPECT_EQ(flow, 600);
  EXPECT_EQ(sonar, 250);
}

TEST(Sensors, QuantisationAndRangeLimits) {
  SensorSuiteParams p = IdealSensors();
  p.gyro.resolution = 0.01;
  p.gyro.range = 1.0;
  SensorSuite sensors(p, kTs, kG, 0.0);
  State x = HoverAt(-1.0);
  x.w_B = Vector3d(0.1234, -5.0, 0.996);
  const Vector3d g = sensors.Sample(0, x, Vector3d::Zero()).gyro_B;
  // Rounded to the nearest step, and saturated at ±range before rounding.
  EXPECT_NEAR(g.x(), 0.12, kAlgebraTol);
  EXPECT_NEAR(g.y(), -1.0, kAlgebraTol);
  EXPECT_NEAR(g.z(), 1.0, kAlgebraTol);
}

TEST(Sonar, MeasuresRangeThroughTheTiltWithinItsConeAndLimits) {
  SensorSuiteParams p = IdealSensors();
  p.sonar.max_tilt = 20.0 * M_PI / 180.0;
  p.sonar.min_range = 0.44;
  p.sonar.max_range = 4.0;
  const double ground_z = 0.2;  // the ground plane need not be z = 0
  auto read = [&](const State& x) { return SensorSuite(p, kTs, kG, ground_z).Sample(0, x, Vector3d::Zero()); };
  // GIVEN a vehicle 1.2 m above the ground, rolled 15° and pitched 10°
  State x = HoverAt(-1.0);
  x.q_IB = QuaternionFromEulerZyx(15.0 * M_PI / 180.0, 10.0 * M_PI / 180.0, 0.7);
  // THEN the range is the height over cos(tilt) = e3·z_B (cos 15° cos 10° for ZYX)
  SensorReadings r = read(x);
  ASSERT_TRUE(r.sonar_valid);
  EXPECT_NEAR(r.sonar_range, 1.2 / (std::cos(15.0 * M_PI / 180.0) * std::cos(10.0 * M_PI / 180.0)), kAlgebraTol);
  // AND beyond the cone, closer than min_range or farther than max_range it is invalid
  x.q_IB = QuaternionFromEulerZyx(25.0 * M_PI / 180.0, 0.0, 0.0);
  EXPECT_FALSE(read(x).sonar_valid);
  EXPECT_FALSE(read(HoverAt(-0.2)).sonar_valid);   // 0.4 m
  EXPECT_TRUE(read(HoverAt(-0.3)).sonar_valid);    // 0.5 m
  EXPECT_FALSE(read(HoverAt(-4.0)).sonar_valid);   // 4.2 m
}

TEST(Sonar, MeasuresFromItsMountPointAndTheCameraSeesFromItsOwn) {
  SensorSuiteParams p = IdealSensors();
  p.sonar.position_B = Vector3d(0.01, -0.02, 0.026);  // m, below and beside the CoM
  p.optical_flow.position_B = Vector3d(0.0, 0.0, 0.026);
  const double ground_z = 0.2;
  auto read = [&](const State& x) { return SensorSuite(p, kTs, kG, ground_z).Sample(0, x, Vector3d::Zero()); };
  // GIVEN a vehicle whose CoM is 1.2 m above the ground, rolled 15° and pitched 10°
  State x = HoverAt(-1.0);
  x.q_IB = QuaternionFromEulerZyx(15.0 * M_PI / 180.0, 10.0 * M_PI / 180.0, 0.7);
  const Matrix3d R = x.q_IB.toRotationMatrix();
  // THEN the sonar ranges from its mount point: (ground_z − z − e3·R r_B) / (e3·z_B)
  const SensorReadings r = read(x);
  ASSERT_TRUE(r.sonar_valid);
  EXPECT_NEAR(r.sonar_range, (1.2 - (R * p.sonar.position_B).z()) / R(2, 2), kAlgebraTol);
  // AND a level vehicle pitching at q sees, from a camera 2.6 cm below the CoM, the flow of the
  // camera's own velocity w × r = (q r_z, 0, 0) at its own height 1.2 − 0.026 m, on top of −q
  State pitching = HoverAt(-1.0);
  pitching.w_B = Vector3d(0.0, 0.5, 0.0);
  const SensorReadings f = read(pitching);
  ASSERT_TRUE(f.flow_valid);
  EXPECT_NEAR(f.flow_B.y(), -(0.5 * 0.026) / (1.2 - 0.026) - 0.5, kAlgebraTol);
  EXPECT_NEAR(f.flow_B.x(), 0.0, kAlgebraTol);
}

TEST(Sonar, DropsOutWithItsConfiguredProbability) {
  SensorSuiteParams p = IdealSensors();
  p.sonar.dropout_probability = 0.1;
  p.seed = 3;
  SensorSuite sensors(p, kTs, kG, 0.0);
  const int n = 20000;
  int dropped = 0;
  for (long k = 0; k < n; ++k) dropped += sensors.Sample(k, HoverAt(-1.0), Vector3d::Zero()).sonar_valid ? 0 : 1;
  // Binomial: mean n p, σ = √(n p (1 − p)).
  const double pr = p.sonar.dropout_probability;
  EXPECT_NEAR(dropped, n * pr, kSigmas * std::sqrt(n * pr * (1 - pr)));
}

TEST(OpticalFlow, ScalesInverselyWithHeightAndIsInvalidNearTheGround) {
  SensorSuiteParams p = IdealSensors();
  p.optical_flow.min_height = 0.4;
  auto read = [&](const State& x) { return SensorSuite(p, kTs, kG, 0.0).Sample(0, x, Vector3d::Zero()); };
  // GIVEN level flight at 0.6 m/s forward, 0.2 m/s right, at 1 m and at 2 m
  State low = HoverAt(-1.0), high = HoverAt(-2.0);
  low.v_I = high.v_I = Vector3d(0.6, 0.2, 0.0);
  const SensorReadings r1 = read(low), r2 = read(high);
  ASSERT_TRUE(r1.flow_valid && r2.flow_valid);
  // THEN flow = (v_y, −v_x)/h, so doubling the height halves it
  EXPECT_NEAR(r1.flow_B.x(), 0.2, kAlgebraTol);
  EXPECT_NEAR(r1.flow_B.y(), -0.6, kAlgebraTol);
  EXPECT_NEAR((r2.flow_B - 0.5 * r1.flow_B).norm(), 0.0, kAlgebraTol);
  // AND a pure rotation gives −(p, q), whatever the height
  State spin = HoverAt(-1.5);
  spin.w_B = Vector3d(0.3, -0.1, 2.0);
  EXPECT_NEAR((read(spin).flow_B - Vector2d(-0.3, 0.1)).norm(), 0.0, kAlgebraTol);
  // AND below the minimum height the camera reports nothing valid
  EXPECT_FALSE(read(HoverAt(-0.3)).flow_valid);
}

TEST(Barometer, NoiseAndBiasMatchTheirConfiguration) {
  SensorSuiteParams p = IdealSensors();
  p.barometer.noise_density = 0.0141;  // m/√Hz
  p.barometer.bias = 0.3;
  p.seed = 5;
  SensorSuite sensors(p, kTs, kG, 0.0);
  const int n = 20000;
  std::vector<Vector3d> v;
  for (long k = 0; k < n; ++k) v.push_back(Vector3d(sensors.Sample(k, HoverAt(-1.5), Vector3d::Zero()).baro_altitude, 0, 0));
  const Moments m = Of(v);
  const double sigma = p.barometer.noise_density * std::sqrt(p.barometer.rate);
  EXPECT_NEAR(m.mean.x(), 1.5 + 0.3, kSigmas * sigma / std::sqrt(n));
  EXPECT_NEAR(m.std.x(), sigma, kSigmas * sigma / std::sqrt(2.0 * n));
}

TEST(Mocap, PoseNoiseMatchesItsConfiguration) {
  SensorSuiteParams p = IdealSensors();
  p.mocap.enabled = true;
  p.mocap.rate = 200.0;
  p.mocap.position_noise_density = 1e-4;
  p.mocap.attitude_noise_density = 2e-4;
  p.seed = 9;
  SensorSuite sensors(p, kTs, kG, 0.0);
  State x = HoverAt(-1.0);
  x.q_IB = QuaternionFromEulerZyx(0.1, 0.2, 0.3);
  const int n = 20000;
  std::vector<Vector3d> dp, dq;
  for (long k = 0; k < n; ++k) {
    const SensorReadings r = sensors.Sample(k, x, Vector3d::Zero());
    dp.push_back(r.mocap_p_I - x.p_I);
    dq.push_back(Minus(r.mocap_q_IB, x.q_IB));
  }
  const Moments mp = Of(dp), mq = Of(dq);
  const double sp = p.mocap.position_noise_density * std::sqrt(p.mocap.rate);
  const double sq = p.mocap.attitude_noise_density * std::sqrt(p.mocap.rate);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mp.std[i], sp, kSigmas * sp / std::sqrt(2.0 * n)) << i;
    EXPECT_NEAR(mq.std[i], sq, kSigmas * sq / std::sqrt(2.0 * n)) << i;
    EXPECT_NEAR(mp.mean[i], 0.0, kSigmas * sp / std::sqrt(n)) << i;
  }
}

// ---- Estimators ----

// A truth that drifts level at constant velocity over flat ground: position, velocity and the
// accelerometer's input are exact, and the optical flow sees the motion.
State DriftingTruth(double t) {
  State x;
  x.v_I = Vector3d(0.3, -0.2, 0.0);
  x.p_I = Vector3d(0.0, 0.0, -1.0) + t * x.v_I;
  return x;
}

// Chi-square quantile by Wilson–Hilferty (relative error < 1e-3 for k ≥ 100, enough for bounds).
double ChiSquareQuantile(double k, double z) {
  const double c = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - c + z * std::sqrt(c), 3);
}

TEST(SimulinkEstimator, ConvergesFromAnAttitudeErrorWithNoiseFreeSensors) {
  // GIVEN noise-free sensors and an estimator started 5° off in roll and pitch
  SensorSuiteParams s = IdealSensors();
  EstimatorParams e;
  e.type = EstimatorType::kSimulink;
  SensorSuite sensors(s, kTs, kG, 0.0);
  StateEstimator est(e, s, kTs, kG, 0.0);
  State start = DriftingTruth(0.0);
  start.q_IB = QuaternionFromEulerZyx(5.0 * M_PI / 180.0, -5.0 * M_PI / 180.0, 0.0);
  est.Reset(start);
  // WHEN it runs for 8 attitude time constants
  const long n = static_cast<long>(8.0 * e.attitude_time_constant / kTs);
  for (long k = 0; k <= n; ++k) est.Update(sensors.Sample(k, DriftingTruth(static_cast<double>(k) * kTs), Vector3d::Zero()));
  // THEN the tilt error has decayed as exp(−t/τ): 5° · e⁻⁸ = 0.0017°, and the velocity is the
  // truth's (the flow and the accelerometer agree once the tilt is right)
  const double tilt_error = Minus(est.estimate().q_IB, Quaterniond::Identity()).norm();
  EXPECT_LT(tilt_error, 5.0 * M_PI / 180.0 * std::exp(-8.0) * 1.5);
  EXPECT_LT((est.estimate().v_I - DriftingTruth(static_cast<double>(n) * kTs).v_I).norm(), 1e-3);
  EXPECT_LT(std::abs(est.estimate().p_I.z() - DriftingTruth(static_cast<double>(n) * kTs).p_I.z()), 1e-3);
}

TEST(SimulinkEstimator, TheFlowCorrectsTheHorizontalVelocityOnly) {
  // GIVEN the estimator at 1 m, pitched 0.2 rad (at a tilt the camera's v_B,x holds −sin θ v_z),
  // at rest, with neither sonar nor flow for 3 s: the velocity's variance has grown on every axis
  SensorSuiteParams s = IdealSensors();
  s.optical_flow.noise_density = 5.2e-3;
  EstimatorParams e;
  e.type = EstimatorType::kSimulink;
  StateEstimator est(e, s, kTs, kG, 0.0);
  State start;
  start.p_I = Vector3d(0.0, 0.0, -1.0);
  start.q_IB = QuaternionFromEulerZyx(0.0, 0.2, 0.0);
  est.Reset(start);
  SensorReadings r;
  r.gyro_valid = r.gyro_fresh = r.accel_valid = r.accel_fresh = true;
  r.accel_B = SpecificForce(start.q_IB, Vector3d::Zero(), kG);
  for (int k = 0; k < 600; ++k) est.Update(r);
  const Vector3d v_before = est.estimate().v_I;
  // WHEN the flow comes back reporting 1 m/s forward in B (a reacquisition's large innovation)
  const double d = 1.0 / std::cos(0.2);
  r.flow_valid = r.flow_fresh = true;
  r.flow_B = Vector2d(0.0, -1.0 / d);  // v_B,x = −(ω_y + w_y) d
  est.Update(r);
  // THEN the horizontal velocity takes it and the vertical velocity does not move: the flight
  // software's velocity filter is not its altitude filter. (Moving v_z through the tilt, as a
  // joint update did, sank it by sin 0.2 · 1 m/s ≈ 0.2 m/s here, and by several m/s after the
  // sonar outages of hardware_like's low passes, where the vehicles then cut thrust.)
  EXPECT_GT(est.estimate().v_I.x() - v_before.x(), 0.5);
  EXPECT_NEAR(est.estimate().v_I.z(), v_before.z(), 1e-3);
}

// A landed vehicle's inertial readings (level, at rest) with an accelerometer error `bias_B`.
SensorReadings LandedReadings(const Vector3d& bias_B) {
  SensorReadings r;
  r.gyro_valid = r.gyro_fresh = r.accel_valid = r.accel_fresh = true;
  r.accel_B = Vector3d(0.0, 0.0, -kG) + bias_B;
  return r;
}

TEST(SimulinkEstimator, OnTheGroundTheFloorResetAndTheAccelerationCutoffHoldTheEstimate) {
  // GIVEN the Simulink estimator on a landed vehicle (CoM 4.6 cm above the floor at z = 0) whose
  // accelerometer errs by 0.1 m/s² forward and 0.5 m/s² down, with no sonar, flow or barometer
  // (all invalid or off near the ground)
  SensorSuiteParams s = IdealSensors();
  EstimatorParams e;
  e.type = EstimatorType::kSimulink;
  const double rest = 0.046;  // m, MathWorks pInitialization.X0
  const Vector3d bias(0.1, 0.0, 0.5);
  const long n = 400;  // 2 s
  const double t = static_cast<double>(n) * kTs;
  auto run = [&](const EstimatorParams& params) {
    StateEstimator est(params, s, kTs, kG, 0.0);
    est.Reset(HoverAt(-rest));
    double max_z = -rest;
    for (long k = 0; k <= n; ++k) max_z = std::max(max_z, est.Update(LandedReadings(bias)).p_I.z());
    return std::make_pair(est.estimate(), max_z);
  };
  // WITHOUT the flight software's near-ground logic the estimate integrates the error: the
  // velocity by a·t (constant acceleration over n periods: a·(n·Ts)) and sinks through the floor
  const auto [free, free_max_z] = run(e);
  EXPECT_NEAR(free.v_I.x(), bias.x() * t, 1e-9);
  EXPECT_NEAR(free.v_I.z(), bias.z() * t, 1e-9);
  EXPECT_GT(free_max_z, 0.5);
  // WITH it (MathWorks: no horizontal acceleration input below 0.4 m; reset to X0 when the
  // estimate is below the floor) the horizontal velocity holds at exactly 0 and the altitude never
  // sinks below the floor by more than one period's propagation
  e.min_height_for_acceleration = 0.4;
  e.floor_reset_height = rest;
  const auto [held, held_max_z] = run(e);
  EXPECT_EQ(held.v_I.x(), 0.0);
  EXPECT_EQ(held.p_I.x(), 0.0);
  EXPECT_LE(held_max_z, 0.0);
  EXPECT_GE(held.p_I.z(), -rest);
}

TEST(SimulinkEstimator, AccelerometerPrefilterDelaysTheAccelerationByItsGroupDelay) {
  // The MathWorks FIR's taps sum to 1 (unity DC gain; to their single-precision round-off) and,
  // symmetric, delay by Σ i h_i = 2.5 samples
  double sum = 0.0, delay = 0.0;
  for (std::size_t i = 0; i < kSimulinkAccelFir.size(); ++i) {
    sum += kSimulinkAccelFir[i];
    delay += static_cast<double>(i) * kSimulinkAccelFir[i];
  }
  constexpr double kTapTol = 1e-7;  // coefficients published to 9 significant digits (float)
  EXPECT_NEAR(sum, 1.0, kTapTol);
  EXPECT_NEAR(delay, 2.5, kTapTol);
  // GIVEN a level vehicle whose accelerometer reads 1 m/s² forward from step 10 on, no aiding, and
  // no attitude correction (so that the velocity is the plain sum of the accelerations)
  SensorSuiteParams s = IdealSensors();
  EstimatorParams e;
  e.type = EstimatorType::kSimulink;
  e.accelerometer_gate = 1e-12;
  const double a = 1.0;  // m/s²
  auto velocity = [&](bool prefilter) {
    e.accelerometer_prefilter = prefilter;
    StateEstimator est(e, s, kTs, kG, 0.0);
    est.Reset(HoverAt(-1.0));
    for (long k = 0; k <= 100; ++k) est.Update(LandedReadings(Vector3d(k >= 10 ? a : 0.0, 0.0, 0.0)));
    return est.estimate().v_I.x();
  };
  // THEN once the step has passed the six taps, the velocity lags the unfiltered one by the
  // group delay: Δv = −2.5 Ts a (to the taps' sum, 1 + 1e-8: over 90 periods 5e-9 m/s)
  EXPECT_NEAR(velocity(true) - velocity(false), -delay * kTs * a, 1e-8);
}

TEST(SimulinkEstimator, CovarianceIsConsistentWithItsErrorsNees) {
  // GIVEN noisy, unbiased, undelayed sensors (the filter's own noise model) and M seeds
  SensorSuiteParams s = IdealSensors();
  s.gyro.noise_density = 5.0e-5;
  s.accelerometer.noise_density = 1.3e-3;
  s.sonar.rate = 25.0;
  s.sonar.noise_density = 2.0e-3;
  s.optical_flow.rate = 60.0;
  s.optical_flow.noise_density = 5.2e-3;
  s.barometer.rate = 50.0;
  s.barometer.noise_density = 0.0141;
  EstimatorParams e;
  e.type = EstimatorType::kSimulink;
  e.process_noise_density = 0.0;  // nothing unmodelled here
  const int runs = 50;
  const std::vector<double> check_times = {2.0, 5.0, 10.0, 20.0};
  std::vector<double> nees(check_times.size(), 0.0);
  for (int m = 0; m < runs; ++m) {
    s.seed = 1000 + static_cast<std::uint64_t>(m);
    // The start is known only to the filter's prior: 1 cm, 1 cm/s and baro_bias_sigma, 1σ.
    NormalRandom prior(s.seed);
    State start = DriftingTruth(0.0);
    start.p_I += 0.01 * prior.Normal3();
    start.v_I += 0.01 * prior.Normal3();
    s.barometer.bias = e.baro_bias_sigma * prior.Normal();
    SensorSuite sensors(s, kTs, kG, 0.0);
    StateEstimator est(e, s, kTs, kG, 0.0);
    est.Reset(start);
    std::size_t next = 0;
    for (long k = 0; next < check_times.size(); ++k) {
      const double t = static_cast<double>(k) * kTs;
      est.Update(sensors.Sample(k, DriftingTruth(t), Vector3d::Zero()));
      if (std::abs(t - check_times[next]) < 0.5 * kTs) {
        // NEES of position and velocity: eᵀ P⁻¹ e, χ² with 6 degrees of freedom if consistent.
        Eigen::Matrix<double, 6, 1> err;
        err << est.translation().head<3>() - DriftingTruth(t).p_I, est.translation().segment<3>(3) - DriftingTruth(t).v_I;
        const Eigen::Matrix<double, 6, 6> P = est.covariance().topLeftCorner<6, 6>();
        nees[next++] += err.dot(P.ldlt().solve(err)) / runs;
      }
    }
  }
  // THEN the average NEES over the runs lies in the two-sided 99.99 % interval of χ²(6M)/M
  // (z = ±3.89), at every checked time.
  const double dof = 6.0 * runs;
  for (std::size_t i = 0; i < check_times.size(); ++i) {
    EXPECT_GT(nees[i], ChiSquareQuantile(dof, -3.89) / runs) << "t = " << check_times[i];
    EXPECT_LT(nees[i], ChiSquareQuantile(dof, 3.89) / runs) << "t = " << check_times[i];
  }
}

TEST(MocapEstimator, TracksThePoseWithBoundedError) {
  // GIVEN motion capture at 100 Hz with 0.5 mm / 2 mrad noise and a noisy IMU
  SensorSuiteParams s = IdealSensors();
  s.gyro.noise_density = 5.0e-5;
  s.accelerometer.noise_density = 1.3e-3;
  s.mocap.enabled = true;
  s.mocap.rate = 100.0;
  s.mocap.position_noise_density = 5e-5;
  s.mocap.attitude_noise_density = 2e-4;
  s.seed = 21;
  EstimatorParams e;
  e.type = EstimatorType::kMocap;
  SensorSuite sensors(s, kTs, kG, 0.0);
  StateEstimator est(e, s, kTs, kG, 0.0);
  est.Reset(DriftingTruth(0.0));
  double max_p = 0.0, max_att = 0.0;
  for (long k = 0; k < 2000; ++k) {
    const double t = static_cast<double>(k) * kTs;
    est.Update(sensors.Sample(k, DriftingTruth(t), Vector3d::Zero()));
    max_p = std::max(max_p, (est.estimate().p_I - DriftingTruth(t).p_I).norm());
    max_att = std::max(max_att, Minus(est.estimate().q_IB, Quaterniond::Identity()).norm());
  }
  // THEN position error stays within 5σ of the mocap noise per axis (√3 · 5 · 0.5 mm ≈ 4.3 mm)
  // and attitude within 5σ of its noise (√3 · 5 · 2 mrad plus 10 ms of gyro propagation)
  EXPECT_LT(max_p, 4.3e-3);
  EXPECT_LT(max_att, 0.0175);
}

// ---- In the loop ----

TEST(EstimatorInTheLoop, NoiseFreeSensorsKeepTheEstimateCloseOnThePaperLemniscate) {
  // GIVEN TG-ELQR flying the paper lemniscate on the Simulink estimator, every sensor ideal
  const ScenarioConfig c = LoadShipped("paper_lemniscate", "tgelqr", {"estimator.type=simulink"});
  const RunResult r = RunScenario(c);
  ASSERT_EQ(r.report.status, RunStatus::kCompleted) << r.report.message;
  // THEN the controller saw an estimate whose attitude error stays below the reference's largest
  // tilt (≈ 4.9°: 0.84 m/s² of horizontal acceleration): in flight the accelerometer measures the
  // thrust direction, not gravity, so the complementary filter can at worst miss the whole tilt.
  double max_att = 0.0, max_v = 0.0;
  for (const Sample& s : r.sim.log) {
    ASSERT_TRUE(s.estimated);
    max_att = std::max(max_att, Minus(s.x_est.q_IB, s.x.q_IB).norm());
    max_v = std::max(max_v, (s.x_est.v_I - s.x.v_I).norm());
  }
  EXPECT_LT(max_att, 4.9 * M_PI / 180.0);
  // AND the optical flow holds the velocity: within a few cm/s although the tilt error puts up
  // to g·δθ ≈ 0.8 m/s² of wrong acceleration into the filter's prediction.
  EXPECT_LT(max_v, 0.05);
  const Metrics& m = r.report.metrics;
  EXPECT_TRUE(r.report.estimation);
  EXPECT_LT(m.estimation_rmse_velocity_3d, 0.02);
  EXPECT_LT(m.estimation_rmse_position_3d, 0.1);  // integrated velocity, no absolute fix in x, y
}

TEST(EstimatorInTheLoop, ARaisedOrLoweredGroundMovesTheSonarHeldFlightWithIt) {
  // GIVEN the PID hovering 1 m above its take-off level (z = 0) on the Mambo's sensors, the flight
  // software measuring altitude from that level (estimator.ground_z = 0), over a ground plane
  // raised or lowered by 0.2 m (a platform, a pit)
  for (const double ground_z : {-0.2, 0.0, 0.2}) {
    const ScenarioConfig c = LoadShipped(
        "hover", "pid",
        {"duration=20", "estimator=../configs/estimators/simulink.yaml", "estimator.ground_z=0",
         "termination.ground_z=" + std::to_string(ground_z)});
    const RunResult r = RunScenario(c);
    ASSERT_EQ(r.report.status, RunStatus::kCompleted) << ground_z << ": " << r.report.message;
    // THEN, settled (t ≥ 10 s), the sonar, which ranges to what is really below, holds the
    // vehicle 1 m above that ground: it climbs over the platform and sinks into the pit, while its
    // estimate still says 1 m above the take-off level. Tolerance: the sonar's 1 cm 1σ per
    // sample (the barometer, absolute and 10× noisier, pulls against it until its bias state
    // absorbs the step); measured within 2.4 mm.
    double true_height = 0.0, est_z = 0.0;
    int n = 0;
    for (const Sample& s : r.sim.log) {
      if (s.t < 10.0) continue;
      true_height += ground_z - s.x.p_I.z();
      est_z += s.x_est.p_I.z();
      ++n;
    }
    true_height /= n;
    est_z /= n;
    EXPECT_NEAR(true_height, 1.0, kSettledHeightTol) << "ground_z " << ground_z;
    EXPECT_NEAR(est_z, -1.0, kSettledHeightTol) << "ground_z " << ground_z;
  }
}

TEST(EstimatorInTheLoop, OutputsGainEstimationColumnsAndMetricsOnlyWhenOn) {
  const ScenarioConfig truth = LoadShipped("hover", "pid", {"duration=0.5"});
  const ScenarioConfig est = LoadShipped("hover", "pid", {"duration=0.5", "estimator.type=simulink"});
  const RunResult a = RunScenario(truth), b = RunScenario(est);
  const std::string csv_a = TimeseriesCsv(a.sim.log, 1), csv_b = TimeseriesCsv(b.sim.log, 1, TimeseriesFormat::kCsv, OutputColumns(est));
  EXPECT_EQ(csv_a.find("est_x"), std::string::npos);
  EXPECT_NE(csv_b.find(",est_x,est_y,est_z,"), std::string::npos);
  EXPECT_EQ(MetricsJson(a.report).find("estimation_"), std::string::npos);
  EXPECT_NE(MetricsJson(b.report).find("\"estimation_rmse_position_3d_m\""), std::string::npos);
  EXPECT_EQ(ResolvedYaml(truth).find("estimator"), std::string::npos);
  EXPECT_NE(ResolvedYaml(est).find("estimator:\n  type: simulink"), std::string::npos);
}

TEST(EstimatorInTheLoop, ResolvedYamlReproducesANoisyRunBitForBit) {
  // GIVEN the Mambo's sensor suite (configs/estimators/simulink.yaml) on a short lemniscate
  const ScenarioConfig c = LoadShipped("paper_lemniscate", "tgelqr",
                                       {"duration=3", "estimator=../configs/estimators/simulink.yaml", "estimator.seed=4",
                                        "plant_mismatch.mass=1.1", "actuator.delay_steps=1"});
  ScenarioConfig again = c;
  const std::string yaml = ResolvedYaml(c);
  const auto file = std::filesystem::temp_directory_path() / ("mambosim_est_resolved_" + std::to_string(::getpid()) + ".yaml");
  WriteFileAtomic(file.string(), yaml);
  again = LoadScenarioConfig(file.string());
  std::filesystem::remove(file);
  // THEN the re-run from resolved.yaml is the same to the byte
  EXPECT_EQ(TimeseriesCsv(RunScenario(c).sim.log, 1, TimeseriesFormat::kCsv, OutputColumns(c)),
            TimeseriesCsv(RunScenario(again).sim.log, 1, TimeseriesFormat::kCsv, OutputColumns(again)));
  EXPECT_EQ(ResolvedYaml(again), yaml);
}

}  // namespace
}  // namespace mambosim
