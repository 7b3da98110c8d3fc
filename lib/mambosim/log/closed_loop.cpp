#include <mambosim/log/closed_loop.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mambosim {

LogReference::LogReference(const FlightLog& log, double start) {
  const Eigen::MatrixXd& p = log.Channel("reference.position", "the log's reference");
  const Eigen::MatrixXd& yaw = log.Channel("reference.yaw", "the log's reference");
  const Eigen::Index k0 = log.IndexAt(log.t[0] + start);
  const Eigen::Index n = log.size() - k0;
  t_ = log.t.tail(n).array() - log.t[k0];
  p_ = p.bottomRows(n);
  yaw_ = yaw.col(0).tail(n);
}

FlatOutput LogReference::Evaluate(double t) const {
  // The last sample at or before t (the set point held since), clamped to the log.
  const auto it = std::upper_bound(t_.data(), t_.data() + t_.size(), t + 1e-9);
  const Eigen::Index k = std::max<Eigen::Index>(0, (it - t_.data()) - 1);
  FlatOutput f;
  f.p_I = p_.row(k).transpose();
  f.yaw = yaw_[k];
  return f;
}

std::vector<StepResponse> StepResponses(const Eigen::VectorXd& t, const Eigen::VectorXd& ref, const Eigen::VectorXd& y,
                                        double min_step, double max_window) {
  std::vector<StepResponse> out;
  const Eigen::Index n = t.size();
  for (Eigen::Index k = 1; k < n; ++k) {
    const double step = ref[k] - ref[k - 1];
    if (std::abs(step) < min_step) continue;
    Eigen::Index end = k + 1;
    while (end < n && ref[end] == ref[k] && t[end] - t[k] < max_window) ++end;
    StepResponse s;
    s.time = t[k];
    s.size = step;
    const double y0 = y[k - 1], target = ref[k];
    double t10 = std::numeric_limits<double>::quiet_NaN(), t90 = t10, peak = 0.0;
    for (Eigen::Index j = k; j < end; ++j) {
      const double frac = (y[j] - y0) / (target - y0);  // progress towards the new set point from where it was
      if (std::isnan(t10) && frac >= 0.1) t10 = t[j];
      if (std::isnan(t90) && frac >= 0.9) t90 = t[j];
      peak = std::max(peak, (y[j] - target) / step);
    }
    s.rise_time = t90 - t10;
    s.overshoot = 100.0 * peak;
    out.push_back(s);
  }
  return out;
}

}  // namespace mambosim
