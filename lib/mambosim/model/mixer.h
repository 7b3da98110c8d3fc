#pragma once
/// Mixer: total thrust and body torques → per-rotor thrusts → motor commands, the inverse of the
/// allocation and command maps of docs/design.md §2 (Simulink's Q2Ts block for the Mambo geometry).
/// Unsaturated: the command range is the hardware's, applied by the Allocator (model/allocator.h).

#include <mambosim/model/vehicle.h>

namespace mambosim {

class Mixer {
 public:
  explicit Mixer(const VehicleParams& v);

  /// Per-rotor thrusts T (N, may be negative if the request is infeasible) for thrust F and τ_B.
  Vector4d RotorThrusts(double thrust, const Vector3d& tau_B) const;

  /// Motor commands (unsaturated) that produce per-rotor thrusts T in steady state.
  Vector4d CommandsFromThrusts(const Vector4d& rotor_thrusts) const;

  /// Per-rotor thrusts that commands produce in steady state: T = b c cmd.
  Vector4d ThrustsFromCommands(const Vector4d& cmd) const;

  /// The wrench the (unsaturated) per-rotor thrusts produce: the forward map M T.
  Wrench WrenchFromThrusts(const Vector4d& rotor_thrusts) const;

  const Matrix4d& allocation() const { return allocation_; }
  const Matrix4d& inverse_allocation() const { return inverse_allocation_; }

 private:
  VehicleParams vehicle_;
  Matrix4d allocation_;
  Matrix4d inverse_allocation_;
};

}  // namespace mambosim
