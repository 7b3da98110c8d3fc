#pragma once
/// When a run ends (docs/design.md §3, §11.5): the state bounds, the ground strike, and with
/// ground contact the feet's touch-downs, hard impacts and the landing at the end.

#include <array>
#include <optional>
#include <string>

#include <mambosim/model/ground.h>
#include <mambosim/model/vehicle.h>
#include <mambosim/schema/archive.h>
#include <mambosim/sim/status.h>

namespace mambosim {

/// Run ends: bounds beyond which a run is "diverged", and the ground plane for "crashed".
struct TerminationBounds {
  double max_position = 100.0;         // m, |p_I|
  double max_speed = 50.0;             // m/s, |v_I|
  double max_rate = 200.0;             // rad/s, |w_B|
  std::optional<double> ground_z = 0.0;  // m (NED): z > ground_z is a ground strike; none = off
};

/// TerminationBounds' keys (the scenario's `termination` section), once.
void VisitTerminationBounds(Archive& a, TerminationBounds& b);

/// Why a run ended.
struct RunEnd {
  RunStatus status;
  std::string message;
};

/// Watches the state at every control instant. With ground contact the plane is a surface to
/// stand on: touching it no longer ends the run; a hard impact (a foot arriving faster than
/// crash_speed) or the body itself below it does.
class TerminationMonitor {
 public:
  /// `ground`: the contact model, or nullptr (contact off).
  TerminationMonitor(const TerminationBounds& bounds, const GroundPlane* ground);
  /// Why the state at t_s ends the run, if it does; tracks the feet's contacts (call in time order).
  std::optional<RunEnd> Check(const State& x, double t_s);
  /// At the end of the full duration: kLanded, saying when it touched down, if a foot is on the ground.
  std::optional<RunEnd> AtEnd() const;

 private:
  TerminationBounds bounds_;
  std::optional<GroundPlane> ground_;
  std::array<bool, 4> foot_contact_{};
  std::array<double, 4> foot_rate_{};
  bool feet_known_ = false;
  double touchdown_time_ = -1.0, touchdown_speed_ = 0.0;
};

}  // namespace mambosim
