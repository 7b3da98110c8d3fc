#pragma once
/// The inner loops below a command level (docs/design.md §3.1): the Simulink FCS's rate,
/// attitude, velocity and position loops with its gains, turning a command at any level above
/// the wrench into the wrench the allocator takes.

#include <mambosim/control/command.h>
#include <mambosim/control/pid.h>

namespace mambosim {

/// The levels above the wrench flown by the FCS's loops: thrust + rates (a proportional rate loop
/// with the FCS's rate gains roll.d, pitch.d, yaw.d: at zero rate setpoints it is the FCS's own
/// rate damping), attitude + thrust (SimulinkAttitudeLoop), velocity (the FCS's xy.d and
/// altitude.d as proportional velocity gains in the heading frame, the hover feed-forward −m g,
/// then the attitude loop) and position (the FCS's position loop, PidController's, then the
/// attitude loop). `model`: the vehicle the flight software believes (mass, thrust limit).
class InnerLoops {
 public:
  InnerLoops(const PidParams& gains, const VehicleParams& model);
  /// The wrench for `c` (a level ≥ kWrench) from the state the controller sees.
  Wrench ToWrench(const Command& c, const State& x);
  void Reset() { attitude_.Reset(); }

 private:
  PidParams p_;
  VehicleParams model_;
  double thrust_limit_;  // N
  SimulinkAttitudeLoop attitude_;
};

}  // namespace mambosim
