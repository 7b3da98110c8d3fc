#pragma once
/// Vertical take-off segment (docs/design.md §11): from rest at a ground point to the flight
/// reference's flat state at its t = 0, then the flight reference shifted by the segment's duration.

#include <memory>

#include <Eigen/Dense>

#include <mambosim/trajectory/reference.h>

namespace mambosim {

class TakeoffReference final : public Reference {
 public:
  /// Per axis (and yaw) the 7th-order polynomial with p, v, a, j given at both ends: at rest at
  /// start_I (yaw: the flight's initial yaw) at t = 0, the flight reference's p, v, a, j at its
  /// start at t = duration; for t ≥ duration, flight(t − duration). Snap is continuous except at
  /// the joint, where it may jump (jerk, and so the body rates, stay continuous). `flight` is
  /// shared, not copied: a sweep's runs that rise to one reference fly one object.
  TakeoffReference(std::shared_ptr<const Reference> flight, const Vector3d& start_I, double duration);
  FlatOutput Evaluate(double t) const override;
  std::string Name() const override { return "takeoff+" + flight_->Name(); }
  /// The flight's, shifted by the segment (the take-off segment itself is sampled: it lasts seconds).
  std::optional<SpecificThrustExtremes> PieceThrustExtremes(double gravity, double duration) const override;
  double duration() const { return duration_; }

 private:
  std::shared_ptr<const Reference> flight_;
  double duration_;
  Eigen::Matrix<double, 4, 8> coeffs_;  // rows x, y, z, yaw; p(τ) = Σ c_k τ^k, τ = t/duration
};

}  // namespace mambosim
