#pragma once
// The geometric controller of geometric.c as a C++ mambosim::Controller: the same arithmetic,
// term by term, so the C plugin, this class (as a plugin, geometric.cpp, or registered in C++)
// and geometric.py fly bit-identical runs.
#include <cmath>
#include <memory>
#include <string>

#include <mambosim/control/controller.h>
#include <mambosim/plugin.h>

namespace example {

using mambosim::Vector3d;

/// The constructor's gains as a plugin declares them (name, default, min, max), in its order;
/// geometric.c declares the same in C.
inline constexpr mambosim_param kGeometricParams[] = {{"position_omega", 2.0, 0.1, 50.0},  // rad/s
                                                      {"position_zeta", 0.9, 0.1, 5.0},
                                                      {"attitude_omega", 20.0, 1.0, 200.0},  // rad/s
                                                      {"attitude_zeta", 0.8, 0.1, 5.0},
                                                      {"altitude_ki", 0.0, 0.0, 100.0}};  // 1/s³; 0: none

class GeometricScalar final : public mambosim::Controller {
 public:
  GeometricScalar(double position_omega, double position_zeta, double attitude_omega, double attitude_zeta,
                  const mambosim::VehicleParams& model, double altitude_ki = 0.0, double control_period = 0.005)
      : kp_(position_omega * position_omega),
        kd_(2.0 * position_zeta * position_omega),
        kr_(attitude_omega * attitude_omega),
        kw_(2.0 * attitude_zeta * attitude_omega),
        ki_(altitude_ki),
        ts_(control_period),
        model_(model) {}

  mambosim::Wrench Step(double, const mambosim::State& x, const mambosim::FlatOutput& r) override {
    const double m = model_.mass;
    const Vector3d& p = x.p_I;
    const Vector3d& v = x.v_I;
    const Vector3d& w = x.w_B;
    double f[3];
    for (int i = 0; i < 3; ++i) f[i] = r.a_I[i] + kp_ * (r.p_I[i] - p[i]) + kd_ * (r.v_I[i] - v[i]);
    f[0] = m * f[0];
    f[1] = m * f[1];
    f[2] = m * (f[2] - model_.gravity);
    if (ki_ > 0.0) {  // the altitude integrator, when on
      z_int_ += ts_ * (r.p_I[2] - p[2]);
      f[2] += m * (ki_ * z_int_);
    }
    const double n_q = std::sqrt(x.q_IB.w() * x.q_IB.w() + x.q_IB.x() * x.q_IB.x() + x.q_IB.y() * x.q_IB.y() +
                                 x.q_IB.z() * x.q_IB.z());
    const double qw = x.q_IB.w() / n_q, qx = x.q_IB.x() / n_q, qy = x.q_IB.y() / n_q, qz = x.q_IB.z() / n_q;
    const double R[9] = {1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy - qw * qz),       2.0 * (qx * qz + qw * qy),
                         2.0 * (qx * qy + qw * qz),       1.0 - 2.0 * (qx * qx + qz * qz), 2.0 * (qy * qz - qw * qx),
                         2.0 * (qx * qz - qw * qy),       2.0 * (qy * qz + qw * qx),       1.0 - 2.0 * (qx * qx + qy * qy)};
    mambosim::Wrench out;
    const double t = -(f[0] * R[2] + f[1] * R[5] + f[2] * R[8]);
    out.thrust = t > 0.0 ? t : 0.0;
    const double n_f = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    const double zd[3] = {-f[0] / n_f, -f[1] / n_f, -f[2] / n_f};
    const double h0 = std::cos(r.yaw), h1 = std::sin(r.yaw);
    double yd[3] = {-zd[2] * h1, zd[2] * h0, zd[0] * h1 - zd[1] * h0};
    const double n_y = std::sqrt(yd[0] * yd[0] + yd[1] * yd[1] + yd[2] * yd[2]);
    for (double& c : yd) c = c / n_y;
    const double xd[3] = {yd[1] * zd[2] - yd[2] * zd[1], yd[2] * zd[0] - yd[0] * zd[2], yd[0] * zd[1] - yd[1] * zd[0]};
    double M[9];
    for (int j = 0; j < 3; ++j) {
      M[0 + j] = xd[0] * R[j] + xd[1] * R[3 + j] + xd[2] * R[6 + j];
      M[3 + j] = yd[0] * R[j] + yd[1] * R[3 + j] + yd[2] * R[6 + j];
      M[6 + j] = zd[0] * R[j] + zd[1] * R[3 + j] + zd[2] * R[6 + j];
    }
    const double eR[3] = {0.5 * (M[7] - M[5]), 0.5 * (M[2] - M[6]), 0.5 * (M[3] - M[1])};
    const mambosim::Matrix3d& J = model_.inertia;
    double u[3], Jw[3];
    for (int i = 0; i < 3; ++i) u[i] = -kr_ * eR[i] - kw_ * w[i];
    for (int i = 0; i < 3; ++i) Jw[i] = J(i, 0) * w[0] + J(i, 1) * w[1] + J(i, 2) * w[2];
    out.tau_B = Vector3d(J(0, 0) * u[0] + J(0, 1) * u[1] + J(0, 2) * u[2] + (w[1] * Jw[2] - w[2] * Jw[1]),
                         J(1, 0) * u[0] + J(1, 1) * u[1] + J(1, 2) * u[2] + (w[2] * Jw[0] - w[0] * Jw[2]),
                         J(2, 0) * u[0] + J(2, 1) * u[1] + J(2, 2) * u[2] + (w[0] * Jw[1] - w[1] * Jw[0]));
    return out;
  }
  const mambosim::VehicleParams& model() const override { return model_; }
  void Reset() override { z_int_ = 0.0; }
  std::string Name() const override { return "geometric"; }

 private:
  double kp_, kd_, kr_, kw_;  // 1/s², 1/s, 1/s², 1/s
  double ki_, ts_;             // 1/s³, s: the altitude integrator (0: none)
  double z_int_ = 0.0;         // m·s
  mambosim::VehicleParams model_;
};

}  // namespace example
