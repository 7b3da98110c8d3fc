#include <mambosim/model/mixer.h>

#include <mambosim/math/check.h>

namespace mambosim {

Mixer::Mixer(const VehicleParams& v) : vehicle_(v), allocation_(AllocationMatrix(v)) {
  Eigen::FullPivLU<Matrix4d> lu(allocation_);
  MAMBOSIM_CHECK(lu.isInvertible(), "rotor geometry gives a singular allocation matrix");
  inverse_allocation_ = lu.inverse();
}

Vector4d Mixer::RotorThrusts(double thrust, const Vector3d& tau_B) const {
  return inverse_allocation_ * Vector4d(thrust, tau_B.x(), tau_B.y(), tau_B.z());
}

Vector4d Mixer::CommandsFromThrusts(const Vector4d& rotor_thrusts) const {
  // T = b ω² = b c cmd  ⇒  cmd = T / (b c)   (Simulink: 1530.7268 = 1/(b·13840.8)).
  return rotor_thrusts / (vehicle_.thrust_coefficient * vehicle_.command_to_speed_sq);
}

Vector4d Mixer::ThrustsFromCommands(const Vector4d& cmd) const {
  return cmd * (vehicle_.thrust_coefficient * vehicle_.command_to_speed_sq);
}

Wrench Mixer::WrenchFromThrusts(const Vector4d& rotor_thrusts) const {
  const Vector4d u = allocation_ * rotor_thrusts;
  return Wrench{u[0], Vector3d(u[1], u[2], u[3])};
}

}  // namespace mambosim
