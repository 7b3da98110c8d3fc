#include "metrics/metrics.h"

#include <cmath>
#include <limits>

namespace mambosim {

Metrics ComputeMetrics(const std::vector<Sample>& log, const MetricsWindow& window) {
  Metrics m;
  Vector3d sum_sq_p = Vector3d::Zero();
  double sum_sq_v = 0.0, sum_sq_att = 0.0, sum_sq_f = 0.0, sum_sq_tau = 0.0;
  int saturated = 0;
  for (const Sample& s : log) {
    if (s.t < window.start || s.t > window.end) continue;
    ++m.samples;
    const Vector3d e_p = s.x.p_I - s.ref.p_I;
    sum_sq_p += e_p.cwiseAbs2();
    m.max_position_error = std::max(m.max_position_error, e_p.norm());
    m.final_position_error = e_p.norm();
    sum_sq_v += (s.x.v_I - s.ref.v_I).squaredNorm();
    sum_sq_att += Minus(s.x.q_IB, s.q_ref).squaredNorm();
    sum_sq_f += s.u.thrust * s.u.thrust;
    sum_sq_tau += s.u.tau_B.squaredNorm();
    saturated += s.saturated ? 1 : 0;
  }
  if (m.samples == 0) {
    // Nothing to measure (window beyond the run, or the run ended before it): not "perfect".
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.rmse_position.setConstant(nan);
    m.rmse_position_3d = m.max_position_error = m.rmse_velocity_3d = m.rms_attitude_error_deg = nan;
    m.rms_thrust = m.rms_torque = m.saturation_fraction = m.final_position_error = nan;
    return m;
  }
  const double n = m.samples;
  m.rmse_position = (sum_sq_p / n).cwiseSqrt();
  m.rmse_position_3d = std::sqrt(sum_sq_p.sum() / n);
  m.rmse_velocity_3d = std::sqrt(sum_sq_v / n);
  m.rms_attitude_error_deg = std::sqrt(sum_sq_att / n) * 180.0 / M_PI;
  m.rms_thrust = std::sqrt(sum_sq_f / n);
  m.rms_torque = std::sqrt(sum_sq_tau / n);
  m.saturation_fraction = saturated / n;
  return m;
}

}  // namespace mambosim
