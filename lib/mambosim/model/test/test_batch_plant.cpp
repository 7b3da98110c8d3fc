// The batched plant (model/batch_plant.h) against the scalar model: its derivative is
// CalcTimeDerivatives' to round-off at random states and commands (with the motor lag and with
// the static map, with and without the constant loads), its RK4 step is a scalar RK4 of
// CalcTimeDerivatives, its error falls as h⁴ (halving the step cuts it ~16×), vehicles not active
// are left untouched, and a vehicle's result does not depend on the size of its block.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/model/batch_plant.h>
#include <mambosim/model/vehicle.h>

namespace mambosim {
namespace {

VehicleParams Mambo(double tau = 0.015) {
  // configs/vehicles/mambo.yaml with its derived coefficients (b, k) and the X layout.
  VehicleParams v;
  v.mass = 0.063;
  v.inertia = Vector3d(5.82857e-5, 7.16914e-5, 1.0e-4).asDiagonal();
  const double a = 0.0624 / std::sqrt(2.0);
  v.rotor_position_B = {Vector3d(a, -a, -0.015876), Vector3d(a, a, -0.015876), Vector3d(-a, a, -0.015876),
                        Vector3d(-a, -a, -0.015876)};
  v.spin = {1, -1, 1, -1};
  v.thrust_coefficient = 4.72e-8;
  v.torque_coefficient = 1.1393e-10;
  v.command_to_speed_sq = 13840.8;
  v.command_min = 10;
  v.command_max = 500;
  v.motor_time_constant = tau;
  return v;
}

struct Random {
  std::mt19937_64 rng{20261223};
  double U(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  State Any() {
    State x;
    x.p_I = Vector3d(U(-3, 3), U(-3, 3), U(-3, 0));
    x.v_I = Vector3d(U(-5, 5), U(-5, 5), U(-5, 5));
    // Not of unit norm: the integrator's quaternion drifts, and the plant uses q/|q|.
    x.q_IB = Quaterniond(U(-1, 1), U(-1, 1), U(-1, 1), U(-1, 1));
    x.q_IB.coeffs() *= U(0.9, 1.1) / x.q_IB.norm();
    x.w_B = Vector3d(U(-20, 20), U(-20, 20), U(-10, 10));
    x.rotor_speed = Vector4d(U(200, 2600), U(200, 2600), U(200, 2600), U(200, 2600));
    return x;
  }
  Vector4d Command() { return Vector4d(U(10, 500), U(10, 500), U(10, 500), U(10, 500)); }
};

// The model's derivative in the engine's layout.
std::array<double, 17> Scalar(const VehicleParams& v, const BatchLoads& l, const State& x, const Vector4d& cmd) {
  Disturbance d;
  d.force_I = l.force_I - l.drag_coefficient * (x.v_I - l.wind_I);
  d.torque_B = l.torque_B;
  const StateDerivative s = CalcTimeDerivatives(v, x, cmd, d);
  std::array<double, 17> out{};
  for (int a = 0; a < 3; ++a) out[a] = s.p_I_dot[a], out[3 + a] = s.v_I_dot[a], out[10 + a] = s.w_B_dot[a];
  for (int a = 0; a < 4; ++a) out[6 + a] = s.q_IB_dot[a], out[13 + a] = s.rotor_speed_dot[a];
  return out;
}

// The largest difference in each block (p, v, q, w, rotor) relative to that block's size.
double BlockRelative(const std::array<double, 17>& got, const std::array<double, 17>& want) {
  const int start[] = {0, 3, 6, 10, 13, 17};
  double worst = 0.0;
  for (int b = 0; b < 5; ++b) {
    double size = 0.0, diff = 0.0;
    for (int j = start[b]; j < start[b + 1]; ++j) {
      size = std::max(size, std::abs(want[j]));
      diff = std::max(diff, std::abs(got[j] - want[j]));
    }
    if (size > 0.0) worst = std::max(worst, diff / size);
    else EXPECT_EQ(diff, 0.0);
  }
  return worst;
}

TEST(BatchPlant, DerivativeIsTheScalarModelsToRoundOff) {
  // GIVEN 1000 random states and commands on the Mambo, with the motor lag and with the static
  // map, without loads and with a constant force, torque and drag in a constant wind WHEN the
  // batch kernel's derivative is compared with CalcTimeDerivatives THEN every block agrees to
  // 3e-15 of its size (a few round-offs: the batch multiplies by 1/|q|, 1/J, 1/m, 1/τ_m, and the
  // body torque is a difference of terms larger than itself).
  constexpr double kTol = 3e-15;
  Random r;
  BatchLoads loaded;
  loaded.force_I = Vector3d(0.01, -0.02, 0.005);
  loaded.torque_B = Vector3d(1e-5, -2e-5, 3e-6);
  loaded.wind_I = Vector3d(1.0, -0.5, 0.2);
  loaded.drag_coefficient = 0.02;
  double worst = 0.0;
  for (const double tau : {0.015, 0.0}) {
    for (const BatchLoads& loads : {BatchLoads{}, loaded}) {
      const VehicleParams v = Mambo(tau);
      const std::size_t n = 1000;
      BatchPlant plant(v, loads, n);
      std::vector<State> xs;
      std::vector<Vector4d> cmds;
      for (std::size_t i = 0; i < n; ++i) {
        xs.push_back(r.Any());
        cmds.push_back(r.Command());
        plant.Set(i, xs.back());
        plant.Hold(i, cmds.back());
      }
      for (std::size_t i = 0; i < n; ++i) {
        const double e = BlockRelative(plant.Derivative(i), Scalar(v, loads, xs[i], cmds[i]));
        worst = std::max(worst, e);
        ASSERT_LE(e, kTol) << "vehicle " << i << " tau " << tau;
      }
    }
  }
  RecordProperty("worst_relative_difference", std::to_string(worst));
  std::printf("worst block-relative difference over 4000 states: %.3g\n", worst);
}

// x + h·k on the engine's layout (the quaternion as a 4-vector, as CVODE's state vector).
State Add(const State& x, double h, const std::array<double, 17>& k) {
  State y = x;
  for (int a = 0; a < 3; ++a) y.p_I[a] += h * k[a], y.v_I[a] += h * k[3 + a], y.w_B[a] += h * k[10 + a];
  y.q_IB = Quaterniond(x.q_IB.w() + h * k[6], x.q_IB.x() + h * k[7], x.q_IB.y() + h * k[8], x.q_IB.z() + h * k[9]);
  for (int a = 0; a < 4; ++a) y.rotor_speed[a] += h * k[13 + a];
  return y;
}

// A scalar classical RK4 of CalcTimeDerivatives (bench/rk4_floor.cpp's), `steps` steps over `period`.
State ScalarRk4(const VehicleParams& v, State x, const Vector4d& cmd, double period, int steps) {
  const double h = period / steps;
  for (int s = 0; s < steps; ++s) {
    const auto k1 = Scalar(v, {}, x, cmd);
    const auto k2 = Scalar(v, {}, Add(x, 0.5 * h, k1), cmd);
    const auto k3 = Scalar(v, {}, Add(x, 0.5 * h, k2), cmd);
    const auto k4 = Scalar(v, {}, Add(x, h, k3), cmd);
    std::array<double, 17> sum{};
    for (int j = 0; j < 17; ++j) sum[j] = k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j];
    x = Add(x, h / 6.0, sum);
  }
  return x;
}

double PositionDifference(const State& a, const State& b) { return (a.p_I - b.p_I).norm(); }

TEST(BatchPlant, Rk4IsAScalarRk4OfTheModelAndConvergesAtFourthOrder) {
  // GIVEN 64 vehicles at random (moderate) states under random held commands
  const VehicleParams v = Mambo();
  Random r;
  const std::size_t n = 64;
  std::vector<State> x0;
  std::vector<Vector4d> cmds;
  for (std::size_t i = 0; i < n; ++i) {
    State x = r.Any();
    x.q_IB.normalize();
    x.w_B *= 0.25;
    x0.push_back(x);
    cmds.push_back(r.Command());
  }
  const double period = 0.05;  // ten control periods: errors large enough to see above round-off
  auto batch = [&](int steps) {
    BatchPlant plant(v, {}, n);
    for (std::size_t i = 0; i < n; ++i) plant.Set(i, x0[i]), plant.Hold(i, cmds[i]);
    plant.Advance(0, n, period, steps);
    std::vector<State> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(plant.Get(i));
    return out;
  };
  // WHEN advanced in one batch THEN each vehicle is the scalar RK4's to round-off
  const std::vector<State> one = batch(4);
  for (std::size_t i = 0; i < n; ++i) {
    const State want = ScalarRk4(v, x0[i], cmds[i], period, 4);
    EXPECT_LT(PositionDifference(one[i], want), 1e-13 * (1.0 + want.p_I.norm())) << i;
    EXPECT_LT((one[i].rotor_speed - want.rotor_speed).norm(), 1e-12 * want.rotor_speed.norm()) << i;
  }
  // AND halving the step cuts the error against a 1024-step solution ~16× (order 4: the ratio of
  // successive errors at 8, 16, 32, 64 steps, h = 6.25 ms … 0.78 ms, is within [12, 20])
  const std::vector<State> fine = batch(1024);
  std::vector<double> err;
  for (const int steps : {8, 16, 32, 64}) {
    const std::vector<State> got = batch(steps);
    double e = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      e = std::max(e, PositionDifference(got[i], fine[i]));
      e = std::max(e, 1e-3 * (got[i].rotor_speed - fine[i].rotor_speed).norm());  // scaled to m
    }
    err.push_back(e);
  }
  for (std::size_t j = 1; j < err.size(); ++j) {
    const double ratio = err[j - 1] / err[j];
    std::printf("error %.3e -> %.3e: ratio %.2f (order %.2f)\n", err[j - 1], err[j], ratio, std::log2(ratio));
    EXPECT_GT(ratio, 12.0) << j;
    EXPECT_LT(ratio, 20.0) << j;
  }
}

TEST(BatchPlant, InactiveVehiclesAndOtherRangesAreLeftAlone) {
  const VehicleParams v = Mambo();
  Random r;
  const std::size_t n = 40;
  BatchPlant plant(v, {}, n);
  std::vector<State> x0;
  for (std::size_t i = 0; i < n; ++i) {
    x0.push_back(r.Any());
    plant.Set(i, x0.back());
    plant.Hold(i, r.Command());
  }
  std::vector<unsigned char> active(n, 1);
  active[3] = active[17] = 0;
  plant.Advance(2, 30, 0.005, 1, active.data());
  for (std::size_t i = 0; i < n; ++i) {
    const bool moved = i >= 2 && i < 30 && active[i];
    EXPECT_EQ(plant.Get(i).p_I != x0[i].p_I, moved) << i;
  }
}

TEST(BatchPlant, AVehicleFliesTheSameInABlockOfAnySize) {
  // Short blocks compute 2, 4 or 8 lanes instead of 16: a vehicle's result must not depend on how
  // many it is integrated with (ranges of 1, 3, 7 and all 23 vehicles, bit for bit).
  const VehicleParams v = Mambo();
  Random r;
  const std::size_t n = 23;
  std::vector<State> x0;
  std::vector<Vector4d> cmds;
  for (std::size_t i = 0; i < n; ++i) x0.push_back(r.Any()), cmds.push_back(r.Command());
  std::vector<std::vector<State>> got;
  for (const std::size_t width : {std::size_t{1}, std::size_t{3}, std::size_t{7}, n}) {
    BatchPlant plant(v, {}, n);
    for (std::size_t i = 0; i < n; ++i) plant.Set(i, x0[i]), plant.Hold(i, cmds[i]);
    for (std::size_t b = 0; b < n; b += width) plant.Advance(b, std::min(n, b + width), 0.005, 2);
    got.emplace_back();
    for (std::size_t i = 0; i < n; ++i) got.back().push_back(plant.Get(i));
  }
  for (std::size_t w = 1; w < got.size(); ++w)
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(got[w][i].p_I, got[0][i].p_I) << w << " " << i;
      EXPECT_EQ(got[w][i].q_IB.coeffs(), got[0][i].q_IB.coeffs()) << w << " " << i;
      EXPECT_EQ(got[w][i].rotor_speed, got[0][i].rotor_speed) << w << " " << i;
    }
}

}  // namespace
}  // namespace mambosim
