#pragma once
/// Tracking-error metrics over an evaluation window (docs/design.md §8).

#include <limits>
#include <string>
#include <vector>

#include <mambosim/math/so3.h>
#include <mambosim/sim/sample.h>

namespace mambosim {

struct MetricsWindow {
  double start = 0.0;                                      // s
  double end = std::numeric_limits<double>::infinity();    // s
};

struct Metrics {
  int samples = 0;                    // samples inside the window
  Vector3d rmse_position = Vector3d::Zero();  // m, per axis
  double rmse_position_3d = 0.0;      // m
  double max_position_error = 0.0;    // m (3-D)
  double rmse_velocity_3d = 0.0;      // m/s
  double rms_attitude_error_deg = 0.0;  // deg, angle of q_ref* ⊗ q
  double rms_thrust = 0.0;            // N, RMS of the commanded thrust
  double rms_torque = 0.0;            // N·m, RMS of |τ_cmd|
  double saturation_fraction = 0.0;   // fraction of samples with any motor command saturated
  double final_position_error = 0.0;  // m, at the last sample in the window
  // Estimation error (estimate − truth), over the samples with an estimator in the loop.
  int estimated_samples = 0;
  Vector3d estimation_rmse_position = Vector3d::Zero();  // m, per axis
  double estimation_rmse_position_3d = 0.0;              // m
  double estimation_rmse_velocity_3d = 0.0;              // m/s
  double estimation_rms_attitude_error_deg = 0.0;        // deg, angle of q_true* ⊗ q_est
};

/// Metrics accumulated sample by sample, so a run can be measured without keeping its log.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const MetricsWindow& window) : window_(window) {}
  /// Takes one sample (ignored outside the window); samples come in time order.
  void Add(const Sample& s);
  /// The metrics of the samples added so far (NaN everywhere if none fell in the window).
  Metrics Result() const;

 private:
  MetricsWindow window_;
  int samples_ = 0;
  Vector3d sum_sq_p_ = Vector3d::Zero();
  double sum_sq_v_ = 0.0, sum_sq_att_ = 0.0, sum_sq_f_ = 0.0, sum_sq_tau_ = 0.0;
  double max_p_ = 0.0, final_p_ = 0.0;
  int saturated_ = 0;
  int estimated_ = 0;
  Vector3d est_sum_sq_p_ = Vector3d::Zero();
  double est_sum_sq_v_ = 0.0, est_sum_sq_att_ = 0.0;
};

/// Metrics over the samples with window.start ≤ t ≤ window.end.
Metrics ComputeMetrics(const std::vector<Sample>& log, const MetricsWindow& window);

}  // namespace mambosim
