#include <mambosim/model/vehicle.h>

#include <cmath>

#include <mambosim/schema/archive.h>

namespace mambosim {

Vector4d RotorSpeedFromCommand(const VehicleParams& v, const Vector4d& cmd) {
  return (v.command_to_speed_sq * cmd.cwiseMax(0.0)).cwiseSqrt();
}

Vector4d RotorThrusts(const VehicleParams& v, const Vector4d& rotor_speed) {
  return v.thrust_coefficient * rotor_speed.cwiseAbs2();
}

Matrix4d AllocationMatrix(const VehicleParams& v) {
  // Rotor i pushes −T_i e3 at D_i: τ = D_i × (−T_i e3) = T_i (−D_y, D_x, 0); its drag torque is
  // −s_i k ω² e3 = −s_i (k/b) T_i e3.
  Matrix4d m;
  const double k_over_b = v.torque_coefficient / v.thrust_coefficient;
  for (int i = 0; i < 4; ++i) {
    const Vector3d& d = v.rotor_position_B[i];
    m(0, i) = 1.0;
    m(1, i) = -d.y();
    m(2, i) = d.x();
    m(3, i) = -v.spin[i] * k_over_b;
  }
  return m;
}

Wrench RotorWrench(const VehicleParams& v, const Vector4d& rotor_speed) {
  const Vector4d t = RotorThrusts(v, rotor_speed);
  Wrench w;
  w.thrust = t.sum();
  for (int i = 0; i < 4; ++i) {
    const Vector3d& d = v.rotor_position_B[i];
    w.tau_B += d.cross(Vector3d(0.0, 0.0, -t[i]));
    w.tau_B.z() -= v.spin[i] * v.torque_coefficient * rotor_speed[i] * rotor_speed[i];
  }
  return w;
}

StateDerivative CalcTimeDerivatives(const VehicleParams& v, const State& x, const Vector4d& cmd,
                                    const Disturbance& d) {
  StateDerivative xd;
  const Vector4d omega_cmd = RotorSpeedFromCommand(v, cmd);
  Vector4d omega;
  if (v.motor_time_constant > 0.0) {
    omega = x.rotor_speed;
    // First-order motor lag  ω̇ = (ω_cmd − ω)/τ_m.
    xd.rotor_speed_dot = (omega_cmd - omega) / v.motor_time_constant;
  } else {
    omega = omega_cmd;
  }
  const Wrench w = RotorWrench(v, omega);
  // The integrator's quaternion drifts off unit norm between renormalisations; the attitude it
  // represents is q/|q| (toRotationMatrix of a non-unit q would scale the thrust by |q|²).
  const Matrix3d R_IB = x.q_IB.normalized().toRotationMatrix();

  xd.p_I_dot = x.v_I;
  // Newton:  m v̇_I = m g e3 + R_IB (−F e3) + f_dist,I.
  xd.v_I_dot = Vector3d(0.0, 0.0, v.gravity) + (R_IB * Vector3d(0.0, 0.0, -w.thrust) + d.force_I) / v.mass;
  // Kinematics:  q̇ = ½ q ⊗ (0, w_B).
  const Quaterniond q_dot = x.q_IB * Quaterniond(0.0, x.w_B.x(), x.w_B.y(), x.w_B.z());
  xd.q_IB_dot = 0.5 * Vector4d(q_dot.w(), q_dot.x(), q_dot.y(), q_dot.z());
  // Euler:  J ẇ = τ − w × (J w), all expressed in B.
  const Vector3d tau_B = w.tau_B + d.torque_B;
  const Vector3d J_w_dot = tau_B - x.w_B.cross(v.inertia * x.w_B);
  // Principal axes (every shipped vehicle): a division, not a 3×3 factorisation per RHS call.
  const bool principal = v.inertia(0, 1) == 0.0 && v.inertia(0, 2) == 0.0 && v.inertia(1, 2) == 0.0 &&
                         v.inertia(1, 0) == 0.0 && v.inertia(2, 0) == 0.0 && v.inertia(2, 1) == 0.0;
  xd.w_B_dot = principal ? Vector3d(J_w_dot.cwiseQuotient(v.inertia.diagonal()))
                         : Vector3d(v.inertia.ldlt().solve(J_w_dot));
  return xd;
}

void VisitPlantMismatch(Archive& a, PlantMismatch& m) {
  a.Number("mass", m.mass, kPositive, false, {"", "× m (1.1: the plant is 10 % heavier than the controller believes)"});
  a.Number("inertia", m.inertia, kPositive, false, {"", "× J, every axis"});
  a.Number("thrust", m.thrust, kPositive, false, {"", "× b, thrust per ω² (0.9: rotors 10 % weaker)"});
  a.Number("torque", m.torque, kPositive, false, {"", "× k, reaction torque per ω² (yaw authority)"});
  a.Number("motor_time_constant", m.motor_time_constant, kPositive, false, {"", "× τ_m"});
}

VehicleParams ApplyMismatch(const VehicleParams& believed, const PlantMismatch& m) {
  VehicleParams plant = believed;
  plant.mass *= m.mass;
  plant.inertia *= m.inertia;
  plant.thrust_coefficient *= m.thrust;
  plant.torque_coefficient *= m.torque;
  plant.motor_time_constant *= m.motor_time_constant;
  return plant;
}

HoverPoint Hover(const VehicleParams& v) {
  HoverPoint h;
  h.rotor_thrust = v.mass * v.gravity / 4.0;
  const double omega_sq = h.rotor_thrust / v.thrust_coefficient;
  h.rotor_speed = std::sqrt(omega_sq);
  h.command = omega_sq / v.command_to_speed_sq;
  return h;
}

double MaxRotorThrust(const VehicleParams& v) {
  return v.thrust_coefficient * v.command_to_speed_sq * v.command_max;
}

}  // namespace mambosim
