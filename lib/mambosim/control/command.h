#pragma once
/// Command levels (docs/design.md §3.1): what a controller (or a stepping caller) commands, from
/// raw motor commands up to position setpoints, and the inner loops that fly every level above
/// the wrench — the MathWorks Parrot Minidrone flight control system's own loops with its gains
/// (PidParams, configs/controllers/pid.yaml), so a user's outer loop sits on the Mambo's inner ones.

#include <array>
#include <optional>
#include <string_view>

#include <mambosim/model/vehicle.h>

namespace mambosim {

/// From the motors up. Each level's four numbers (Command::u):
enum class CommandLevel {
  kMotors,       // motor commands cmd1..cmd4 (the plant's command units), clamped to its range
  kRotorSpeeds,  // rotor speeds ω1..ω4, rad/s: the commands whose static map holds them
  kWrench,       // collective thrust F (N, along −z_B) and body torque τ_B (N·m): the allocator's input
  kThrustRates,  // F (N) and body rates p, q, r (rad/s): the rate loop makes τ_B
  kAttitude,     // F (N) and roll, pitch, yaw (rad, ZYX): the attitude loop, then the wrench
  kVelocity,     // v_I (m/s, NED) and yaw (rad): the velocity loop makes attitude and thrust
  kPosition,     // p_I (m, NED) and yaw (rad): the FCS's position loop makes attitude and thrust
};

/// Every level's name, in CommandLevel order: motors, rotor_speeds, wrench, thrust_rates,
/// attitude, velocity, position.
const std::array<const char*, 7>& CommandLevelNames();
const char* ToString(CommandLevel level);
std::optional<CommandLevel> ParseCommandLevel(std::string_view name);

/// One command at a level.
struct Command {
  CommandLevel level = CommandLevel::kWrench;
  Vector4d u = Vector4d::Zero();  // the level's four numbers (see CommandLevel)
};
inline Command WrenchCommand(const Wrench& w) { return {CommandLevel::kWrench, Vector4d(w.thrust, w.tau_B.x(), w.tau_B.y(), w.tau_B.z())}; }

}  // namespace mambosim
