#include <mambosim/control/command.h>
#include <mambosim/control/inner_loops.h>

#include <algorithm>
#include <cmath>

#include <mambosim/math/check.h>
#include <mambosim/math/so3.h>

namespace mambosim {

const std::array<const char*, 7>& CommandLevelNames() {
  static const std::array<const char*, 7> names = {"motors",   "rotor_speeds", "wrench",  "thrust_rates",
                                                   "attitude", "velocity",     "position"};
  return names;
}

const char* ToString(CommandLevel level) { return CommandLevelNames()[static_cast<std::size_t>(level)]; }

std::optional<CommandLevel> ParseCommandLevel(std::string_view name) {
  for (std::size_t i = 0; i < CommandLevelNames().size(); ++i)
    if (name == CommandLevelNames()[i]) return static_cast<CommandLevel>(i);
  return std::nullopt;
}

InnerLoops::InnerLoops(const PidParams& gains, const VehicleParams& model)
    : p_(gains),
      model_(model),
      thrust_limit_(4.0 * gains.thrust_limit_fraction * MaxRotorThrust(model)),
      attitude_(gains) {}

Wrench InnerLoops::ToWrench(const Command& c, const State& x) {
  const Vector4d& u = c.u;
  switch (c.level) {
    case CommandLevel::kWrench: return Wrench{u[0], u.tail<3>()};
    case CommandLevel::kThrustRates: {
      // Proportional rate loop with the FCS's rate gains (its attitude loop's derivative terms).
      const Vector3d gain(p_.roll_d, p_.pitch_d, p_.yaw_d);
      return Wrench{u[0], gain.cwiseProduct(u.tail<3>() - x.w_B)};
    }
    case CommandLevel::kAttitude: {
      const Vector3d euler = EulerZyxFromQuaternion(x.q_IB);
      return Wrench{u[0], attitude_.Torque(euler, x.w_B, u[1], u[2], u[3])};
    }
    case CommandLevel::kVelocity: {
      // Heading-frame velocity error through the FCS's velocity gains (xy.d, altitude.d) → roll
      // and pitch references and the signed force about the hover feed-forward.
      const Vector3d euler = EulerZyxFromQuaternion(x.q_IB);
      const double yaw = euler.z(), cy = std::cos(yaw), sy = std::sin(yaw);
      const Vector3d v_B = x.q_IB.conjugate() * x.v_I;
      const double vx_ref = cy * u[0] + sy * u[1], vy_ref = -sy * u[0] + cy * u[1];
      const double pitch_ref = p_.xy_d * (v_B.x() - vx_ref);
      const double roll_ref = -p_.xy_d * (v_B.y() - vy_ref);
      const double w0 = -model_.mass * model_.gravity;
      const double f_signed = std::clamp(-p_.z_d * (x.v_I.z() - u[2]) + w0, -thrust_limit_, thrust_limit_);
      return Wrench{-f_signed, attitude_.Torque(euler, x.w_B, roll_ref, pitch_ref, u[3])};
    }
    case CommandLevel::kPosition: {
      const Vector3d euler = EulerZyxFromQuaternion(x.q_IB);
      const AttitudeSetpoint sp = SimulinkPositionLoop(p_, model_, thrust_limit_, x, euler, u.head<3>());
      return Wrench{sp.thrust, attitude_.Torque(euler, x.w_B, sp.roll, sp.pitch, u[3])};
    }
    case CommandLevel::kMotors:
    case CommandLevel::kRotorSpeeds: break;
  }
  MAMBOSIM_CHECK(false, "InnerLoops::ToWrench: motor-level commands bypass the allocator (Simulator::CommandMotors)");
  return {};
}

}  // namespace mambosim
