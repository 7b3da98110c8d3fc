#pragma once
/// Closed loop against a real flight (docs/design.md §13.6): the log's own reference (position and
/// yaw set points, held between samples) as a mambosim Reference, and the step-response figures
/// that compare a simulated flight of it with the logged one.

#include <string>
#include <vector>

#include <Eigen/Core>

#include <mambosim/log/flight_log.h>
#include <mambosim/trajectory/reference.h>

namespace mambosim {

/// The log's reference.position and reference.yaw from `start` on (time 0 = the log's `start`),
/// held between samples (zero-order hold, no derivatives: the PID sees set-point steps, as the
/// flight software's did).
class LogReference final : public Reference {
 public:
  LogReference(const FlightLog& log, double start);
  FlatOutput Evaluate(double t) const override;
  std::string Name() const override { return "log"; }

 private:
  Eigen::VectorXd t_;
  Eigen::MatrixXd p_;
  Eigen::VectorXd yaw_;
};

/// One set-point step of a response: the rise time (10 → 90 % of the step), the overshoot beyond
/// the new set point (% of the step), up to the next step or `max_window` s.
struct StepResponse {
  double time = 0.0;     // s, when the set point changed
  double size = 0.0;     // the step (m or rad; altitude steps signed up-positive)
  double rise_time = 0.0;  // s (NaN if 90 % was not reached)
  double overshoot = 0.0;  // %
};
/// The steps of `ref` larger than `min_step` in the series `y` (same grid `t`).
std::vector<StepResponse> StepResponses(const Eigen::VectorXd& t, const Eigen::VectorXd& ref, const Eigen::VectorXd& y,
                                        double min_step, double max_window = 3.0);

}  // namespace mambosim
