#include <mambosim/sim/options.h>

namespace mambosim {

void VisitDisturbanceOptions(Archive& a, DisturbanceOptions& d) {
  a.Vec3("force", d.force_I, kAnyNumber, false, {"N", "constant force, in I"});
  a.Vec3("torque", d.torque_B, kAnyNumber, false, {"N·m", "constant torque, in B"});
  a.Vec3("wind", d.wind_I, kAnyNumber, false, {"m/s", "constant wind for drag_coefficient, in I"});
  a.Number("drag_coefficient", d.drag_coefficient, kNonNegative, false, {"N/(m/s)", "f = −c (v − wind)"});
}

void VisitActuatorOptions(Archive& a, ActuatorOptions& o) {
  a.Integer("delay_steps", o.delay_steps, 0, 1000, false,
            {"", "control periods from a command to the motors (they hold the initial speeds until the first)"});
}

}  // namespace mambosim
