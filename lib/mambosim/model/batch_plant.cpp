#include <mambosim/model/batch_plant.h>

#include <algorithm>
#include <cmath>

#include <mambosim/math/check.h>

namespace mambosim {

namespace {
constexpr int kB = BatchPlant::kBlock;
constexpr int kN = BatchPlant::kComponents;
constexpr int kP = 0, kV = 3, kQ = 6, kW = 10, kR = 13;  // the engine's layout (sim/engine.h)
}  // namespace

BatchPlant::BatchPlant(const VehicleParams& plant, const BatchLoads& loads, std::size_t n)
    : plant_(plant), with_rotors_(plant.motor_time_constant > 0.0), n_(n), y_(kN * n, 0.0), w_cmd_(4 * n, 0.0) {
  const Matrix3d& J = plant.inertia;
  MAMBOSIM_CHECK(J(0, 1) == 0.0 && J(0, 2) == 0.0 && J(1, 2) == 0.0 && J(1, 0) == 0.0 && J(2, 0) == 0.0 && J(2, 1) == 0.0,
                 "BatchPlant: the inertia must be diagonal (principal axes)");
  MAMBOSIM_CHECK(plant.thrust_coefficient > 0.0 && plant.mass > 0.0 && J.diagonal().minCoeff() > 0.0,
                 "BatchPlant: needs mass, inertia and thrust coefficient > 0");
  k_.b = plant.thrust_coefficient;
  k_.c = plant.command_to_speed_sq;
  k_.inv_mass = 1.0 / plant.mass;
  k_.gravity = plant.gravity;
  k_.inv_tau = with_rotors_ ? 1.0 / plant.motor_time_constant : 0.0;
  for (int a = 0; a < 3; ++a) {
    k_.J[a] = J(a, a);
    k_.inv_J[a] = 1.0 / J(a, a);
    k_.force[a] = loads.force_I[a];
    k_.torque[a] = loads.torque_B[a];
    k_.wind[a] = loads.wind_I[a];
  }
  k_.drag = loads.drag_coefficient;
  for (std::size_t i = 0; i < 4; ++i) {
    const Vector3d& d = plant.rotor_position_B[i];
    k_.neg_dy[i] = -d.y();
    k_.dx[i] = d.x();
    k_.sk[i] = plant.spin[i] * plant.torque_coefficient;
  }
  for (std::size_t i = 0; i < n; ++i) y_[static_cast<std::size_t>(kQ) * n + i] = 1.0;
}

State BatchPlant::Get(std::size_t i) const {
  const auto at = [&](int j) { return y_[static_cast<std::size_t>(j) * n_ + i]; };
  State x;
  x.p_I = Vector3d(at(kP), at(kP + 1), at(kP + 2));
  x.v_I = Vector3d(at(kV), at(kV + 1), at(kV + 2));
  x.q_IB = Quaterniond(at(kQ), at(kQ + 1), at(kQ + 2), at(kQ + 3));
  x.w_B = Vector3d(at(kW), at(kW + 1), at(kW + 2));
  x.rotor_speed = Vector4d(at(kR), at(kR + 1), at(kR + 2), at(kR + 3));
  return x;
}

void BatchPlant::Set(std::size_t i, const State& x) {
  const auto put = [&](int j, double v) { y_[static_cast<std::size_t>(j) * n_ + i] = v; };
  for (int a = 0; a < 3; ++a) put(kP + a, x.p_I[a]), put(kV + a, x.v_I[a]), put(kW + a, x.w_B[a]);
  put(kQ, x.q_IB.w()), put(kQ + 1, x.q_IB.x()), put(kQ + 2, x.q_IB.y()), put(kQ + 3, x.q_IB.z());
  for (int r = 0; r < 4; ++r) put(kR + r, x.rotor_speed[r]);
}

void BatchPlant::Hold(std::size_t i, const Vector4d& cmd) {
  const Vector4d w = RotorSpeedFromCommand(plant_, cmd);  // the model's own map
  for (std::size_t r = 0; r < 4; ++r) w_cmd_[r * n_ + i] = w[static_cast<int>(r)];
}

void BatchPlant::Normalise(std::size_t i) {
  Quaterniond q(y_[kQ * n_ + i], y_[(kQ + 1) * n_ + i], y_[(kQ + 2) * n_ + i], y_[(kQ + 3) * n_ + i]);
  q.normalize();
  y_[kQ * n_ + i] = q.w(), y_[(kQ + 1) * n_ + i] = q.x(), y_[(kQ + 2) * n_ + i] = q.y(), y_[(kQ + 3) * n_ + i] = q.z();
}

// CalcTimeDerivatives (model/vehicle.cpp) for kBlock vehicles, each loop over the block one
// vectorised pass. The sums and products are the scalar model's, in its order (Eigen's sum of
// four thrusts pairs them (0+2)+(1+3)); q/|q|, τ/J, F/m and (ω_cmd − ω)/τ_m multiply by the
// reciprocal instead of dividing (≤ 1 ulp each).
namespace {

// One pass over a block, the motor lag a compile-time choice so the loop body is straight-line
// code (a branch in it stops GCC vectorising the loop over vehicles).
// The blocks do not overlap (__restrict) and the coefficients are a local copy: without these GCC
// cannot prove the stores to dy leave y and the coefficients alone, and does not vectorise.
// The first kLanes lanes of the block are computed (fewer than kBlock for a last, short block).
template <bool kWithRotors, int kLanes, class C>
void BlockRhs(const C& coefficients, const double (*__restrict y)[kB], const double (*__restrict w_cmd)[kB],
              double (*__restrict dy)[kB]) {
  const C c = coefficients;
  for (int i = 0; i < kLanes; ++i) {
    double w[4];
    for (int r = 0; r < 4; ++r) w[r] = kWithRotors ? y[kR + r][i] : w_cmd[r][i];
    double t[4];
    for (int r = 0; r < 4; ++r) t[r] = c.b * (w[r] * w[r]);
    const double thrust = (t[0] + t[2]) + (t[1] + t[3]);
    double tau_x = c.neg_dy[0] * t[0], tau_y = c.dx[0] * t[0], tau_z = -(c.sk[0] * w[0] * w[0]);
    for (int r = 1; r < 4; ++r) {
      tau_x += c.neg_dy[r] * t[r];
      tau_y += c.dx[r] * t[r];
      tau_z -= c.sk[r] * w[r] * w[r];
    }
    // The attitude of q/|q|: the third column of its rotation matrix (Eigen's toRotationMatrix).
    const double qw = y[kQ][i], qx = y[kQ + 1][i], qy = y[kQ + 2][i], qz = y[kQ + 3][i];
    const double inv_norm = 1.0 / std::sqrt((qx * qx + qz * qz) + (qy * qy + qw * qw));
    const double nw = qw * inv_norm, nx = qx * inv_norm, ny = qy * inv_norm, nz = qz * inv_norm;
    const double tx = 2.0 * nx, ty = 2.0 * ny, tz = 2.0 * nz;
    const double r02 = tz * nx + ty * nw, r12 = tz * ny - tx * nw, r22 = 1.0 - (tx * nx + ty * ny);
    const double vx = y[kV][i], vy = y[kV + 1][i], vz = y[kV + 2][i];
    dy[kP][i] = vx;
    dy[kP + 1][i] = vy;
    dy[kP + 2][i] = vz;
    // Newton: m v̇_I = m g e3 + R_IB (−F e3) + f_I, f_I = f − c_d (v_I − wind_I).
    const double fx = c.force[0] - c.drag * (vx - c.wind[0]);
    const double fy = c.force[1] - c.drag * (vy - c.wind[1]);
    const double fz = c.force[2] - c.drag * (vz - c.wind[2]);
    dy[kV][i] = (r02 * -thrust + fx) * c.inv_mass;
    dy[kV + 1][i] = (r12 * -thrust + fy) * c.inv_mass;
    dy[kV + 2][i] = c.gravity + (r22 * -thrust + fz) * c.inv_mass;
    // q̇ = ½ q ⊗ (0, w_B), of the stored (not normalised) q.
    const double px = y[kW][i], py = y[kW + 1][i], pz = y[kW + 2][i];
    dy[kQ][i] = 0.5 * ((-(qx * px) - qy * py) - qz * pz);
    dy[kQ + 1][i] = 0.5 * ((qw * px + qy * pz) - qz * py);
    dy[kQ + 2][i] = 0.5 * ((qw * py + qz * px) - qx * pz);
    dy[kQ + 3][i] = 0.5 * ((qw * pz + qx * py) - qy * px);
    // Euler: J ẇ = τ − w × (J w), J diagonal.
    const double jx = c.J[0] * px, jy = c.J[1] * py, jz = c.J[2] * pz;
    dy[kW][i] = ((tau_x + c.torque[0]) - (py * jz - pz * jy)) * c.inv_J[0];
    dy[kW + 1][i] = ((tau_y + c.torque[1]) - (pz * jx - px * jz)) * c.inv_J[1];
    dy[kW + 2][i] = ((tau_z + c.torque[2]) - (px * jy - py * jx)) * c.inv_J[2];
    // The first-order motor lag ω̇ = (ω_cmd − ω)/τ_m (none with the static map).
    for (int r = 0; r < 4; ++r) dy[kR + r][i] = kWithRotors ? (w_cmd[r][i] - w[r]) * c.inv_tau : 0.0;
  }
}

// `substeps` classical RK4 steps of h (the 1-2-2-1 weights, as bench/rk4_floor.cpp) of the first
// kLanes lanes of y under the held commands.
template <bool kWithRotors, int kLanes, class C>
void Rk4Block(const C& c, double (*y)[kB], const double (*w_cmd)[kB], int substeps, double h) {
  const double half = 0.5 * h, sixth = h / 6.0;
  alignas(64) double stage[kN][kB], k[kN][kB], k1[kN][kB], k23[kN][kB];
  for (int s = 0; s < substeps; ++s) {
    BlockRhs<kWithRotors, kLanes>(c, y, w_cmd, k1);
    for (int j = 0; j < kN; ++j)
      for (int l = 0; l < kLanes; ++l) stage[j][l] = y[j][l] + half * k1[j][l];
    BlockRhs<kWithRotors, kLanes>(c, stage, w_cmd, k23);
    for (int j = 0; j < kN; ++j)
      for (int l = 0; l < kLanes; ++l) stage[j][l] = y[j][l] + half * k23[j][l];
    BlockRhs<kWithRotors, kLanes>(c, stage, w_cmd, k);
    for (int j = 0; j < kN; ++j)
      for (int l = 0; l < kLanes; ++l) {
        stage[j][l] = y[j][l] + h * k[j][l];
        k23[j][l] += k[j][l];
      }
    BlockRhs<kWithRotors, kLanes>(c, stage, w_cmd, k);
    for (int j = 0; j < kN; ++j)
      for (int l = 0; l < kLanes; ++l) y[j][l] += sixth * ((k1[j][l] + 2.0 * k23[j][l]) + k[j][l]);
  }
}

template <bool kWithRotors, class C>
void Rk4Lanes(std::size_t m, const C& c, double (*y)[kB], const double (*w_cmd)[kB], int substeps, double h) {
  // A short block (a small batch, the last of a range) computes 2, 4 or 8 lanes, not 16.
  if (m <= 2) Rk4Block<kWithRotors, 2>(c, y, w_cmd, substeps, h);
  else if (m <= 4) Rk4Block<kWithRotors, 4>(c, y, w_cmd, substeps, h);
  else if (m <= 8) Rk4Block<kWithRotors, 8>(c, y, w_cmd, substeps, h);
  else Rk4Block<kWithRotors, kB>(c, y, w_cmd, substeps, h);
}

}  // namespace

void BatchPlant::Rhs(const Coefficients& c, bool with_rotors, const Block& y, const double (&w_cmd)[4][kBlock],
                     Block& dy) {
  if (with_rotors) BlockRhs<true, kB>(c, y, w_cmd, dy);
  else BlockRhs<false, kB>(c, y, w_cmd, dy);
}

void BatchPlant::Load(std::size_t begin, std::size_t m, Block& y, double (&w_cmd)[4][kBlock]) const {
  // Lanes past the last vehicle repeat it (a valid state: no NaN or denormal in the spare lanes).
  for (int j = 0; j < kN; ++j) {
    const double* src = y_.data() + static_cast<std::size_t>(j) * n_ + begin;
    for (std::size_t l = 0; l < static_cast<std::size_t>(kB); ++l) y[j][l] = src[std::min(l, m - 1)];
  }
  for (std::size_t r = 0; r < 4; ++r) {
    const double* src = w_cmd_.data() + r * n_ + begin;
    for (std::size_t l = 0; l < static_cast<std::size_t>(kB); ++l) w_cmd[r][l] = src[std::min(l, m - 1)];
  }
}

std::array<double, BatchPlant::kComponents> BatchPlant::Derivative(std::size_t i) const {
  MAMBOSIM_CHECK(i < n_, "BatchPlant::Derivative: no such vehicle");
  alignas(64) Block y, dy;
  alignas(64) double w_cmd[4][kB];
  Load(i, 1, y, w_cmd);
  Rhs(k_, with_rotors_, y, w_cmd, dy);
  std::array<double, kComponents> out{};
  for (int j = 0; j < kN; ++j) out[static_cast<std::size_t>(j)] = dy[j][0];
  return out;
}

void BatchPlant::Advance(std::size_t begin, std::size_t end, double period, int substeps, const unsigned char* active) {
  MAMBOSIM_CHECK(substeps >= 1 && begin <= end && end <= n_, "BatchPlant::Advance: bad range or substeps");
  const double h = period / substeps;
  alignas(64) Block y;
  alignas(64) double w_cmd[4][kB];
  for (std::size_t b = begin; b < end; b += kB) {
    const std::size_t m = std::min<std::size_t>(kB, end - b);
    if (active && std::none_of(active + b, active + b + m, [](unsigned char a) { return a != 0; })) continue;
    Load(b, m, y, w_cmd);
    if (with_rotors_) Rk4Lanes<true>(m, k_, y, w_cmd, substeps, h);
    else Rk4Lanes<false>(m, k_, y, w_cmd, substeps, h);
    // With the static map the rotor speeds are the held command's (what the engine logs).
    if (!with_rotors_)
      for (int r = 0; r < 4; ++r)
        for (int l = 0; l < kB; ++l) y[kR + r][l] = w_cmd[r][l];
    for (int j = 0; j < kN; ++j) {
      double* dst = y_.data() + static_cast<std::size_t>(j) * n_ + b;
      for (std::size_t l = 0; l < m; ++l)
        if (!active || active[b + l]) dst[l] = y[j][l];
    }
  }
}

}  // namespace mambosim
