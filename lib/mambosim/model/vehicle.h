#pragma once
/// Mambo vehicle parameters and the rotor / motor / rigid-body model (docs/design.md §2).

#include <array>

#include <Eigen/Dense>

namespace mambosim {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::Vector4d;

class Archive;  // mambosim/schema/archive.h: how parameter structs declare their keys

/// Physical parameters of a quadrotor. All values come from configs/vehicles/*.yaml.
struct VehicleParams {
  double mass = 0.0;                      // kg
  Matrix3d inertia = Matrix3d::Zero();    // kg·m², body frame B
  std::array<Vector3d, 4> rotor_position_B{};  // m, D_i in B
  std::array<double, 4> spin{};           // +1: clockwise seen from above
  double thrust_coefficient = 0.0;        // b, N/(rad/s)²
  double torque_coefficient = 0.0;        // k, N·m/(rad/s)²
  double command_to_speed_sq = 0.0;       // (rad/s)² per motor command unit
  double command_min = 0.0;               // motor command units
  double command_max = 0.0;               // motor command units
  double motor_time_constant = 0.0;       // s; 0 = static map (rotor speed follows command at once)
  double gravity = 9.81;                  // m/s²
};

/// A plant that differs from the vehicle the controller believes in (docs/design.md §2, fidelity
/// extensions): each field multiplies the believed value. All 1 = no mismatch.
struct PlantMismatch {
  double mass = 1.0;                 // × m
  double inertia = 1.0;              // × J (every axis)
  double thrust = 1.0;               // × b, thrust per ω²
  double torque = 1.0;               // × k, rotor reaction torque per ω²
  double motor_time_constant = 1.0;  // × τ_m
  bool IsNone() const {
    return mass == 1.0 && inertia == 1.0 && thrust == 1.0 && torque == 1.0 && motor_time_constant == 1.0;
  }
};

/// PlantMismatch's keys (the scenario's `plant_mismatch` section), once.
void VisitPlantMismatch(Archive& a, PlantMismatch& m);

/// The vehicle `believed` with every parameter of `m` scaled: the plant that is flown.
VehicleParams ApplyMismatch(const VehicleParams& believed, const PlantMismatch& m);

/// The rigid-body state: position and velocity of B in I, attitude q_IB, body rates, rotor speeds.
struct State {
  Vector3d p_I = Vector3d::Zero();                 // m
  Vector3d v_I = Vector3d::Zero();                 // m/s
  Quaterniond q_IB = Quaterniond::Identity();
  Vector3d w_B = Vector3d::Zero();                 // rad/s
  Vector4d rotor_speed = Vector4d::Zero();         // rad/s (magnitudes)
};

/// Time derivative of State (q̇ kept as a quaternion-shaped 4-vector).
struct StateDerivative {
  Vector3d p_I_dot = Vector3d::Zero();
  Vector3d v_I_dot = Vector3d::Zero();
  Vector4d q_IB_dot = Vector4d::Zero();  // (w, x, y, z)
  Vector3d w_B_dot = Vector3d::Zero();
  Vector4d rotor_speed_dot = Vector4d::Zero();
};

/// External disturbances acting on the body.
struct Disturbance {
  Vector3d force_I = Vector3d::Zero();   // N
  Vector3d torque_B = Vector3d::Zero();  // N·m
};

/// A rotor wrench: thrust magnitude along −z_B and torque about B's origin. What a controller
/// commands (model/allocator.h turns it into motor commands) and what the rotors produce.
struct Wrench {
  double thrust = 0.0;                  // N
  Vector3d tau_B = Vector3d::Zero();    // N·m
};

/// Steady rotor speed for a (saturated) command: ω = sqrt(command_to_speed_sq · cmd).
Vector4d RotorSpeedFromCommand(const VehicleParams& v, const Vector4d& cmd);

/// Per-rotor thrusts T_i = b ω_i².
Vector4d RotorThrusts(const VehicleParams& v, const Vector4d& rotor_speed);

/// The allocation matrix M with [F; τ_B] = M T (T: per-rotor thrusts), docs/design.md §2.
Matrix4d AllocationMatrix(const VehicleParams& v);

/// Rotor wrench for the given rotor speeds.
Wrench RotorWrench(const VehicleParams& v, const Vector4d& rotor_speed);

/// Plant derivatives (docs/design.md §2). `cmd` is the held motor command (already saturated).
/// With motor_time_constant == 0 the rotor speeds in `x` are ignored and taken from `cmd`.
StateDerivative CalcTimeDerivatives(const VehicleParams& v, const State& x, const Vector4d& cmd,
                                    const Disturbance& d = {});

/// Hover: per-rotor thrust m g / 4, its motor command and rotor speed.
struct HoverPoint {
  double rotor_thrust;   // N
  double command;        // motor command units
  double rotor_speed;    // rad/s
};
HoverPoint Hover(const VehicleParams& v);

/// Largest per-rotor thrust, at command_max.
double MaxRotorThrust(const VehicleParams& v);

}  // namespace mambosim
