#include <mambosim/control/pid.h>

#include <algorithm>
#include <cmath>

#include <mambosim/math/so3.h>

namespace mambosim {

PidController::PidController(const PidParams& params, const VehicleParams& model)
    : params_(params),
      model_(model),
      thrust_limit_(4.0 * params.thrust_limit_fraction * MaxRotorThrust(model)),
      attitude_(params) {}

void PidController::Reset() { attitude_.Reset(); }

void SimulinkAttitudeLoop::Reset() {
  pitch_integrator_ = Integrator{};
  roll_integrator_ = Integrator{};
}

double SimulinkAttitudeLoop::StepIntegrator(Integrator& integ, double error) const {
  const double output = integ.state;  // forward Euler: y[k] = x[k]
  const double input = error - p_.anti_windup_gain * integ.prev_output;
  integ.state = std::clamp(integ.state + p_.ts * input, -p_.integrator_limit, p_.integrator_limit);
  integ.prev_output = output;
  return output;
}

Vector3d SimulinkAttitudeLoop::Torque(const Vector3d& euler, const Vector3d& w_B, double roll_ref, double pitch_ref,
                                      double yaw_ref) {
  const double roll = euler.x(), pitch = euler.y(), yaw = euler.z();
  // Attitude PID on Euler angles, derivative on the body rates.
  const double e_pitch = pitch_ref - pitch;
  const double e_roll = roll_ref - roll;
  const double i_pitch = StepIntegrator(pitch_integrator_, e_pitch);
  const double i_roll = StepIntegrator(roll_integrator_, e_roll);
  const double tau_pitch = p_.pitch_p * e_pitch + p_.pitch_i * i_pitch - p_.pitch_d * w_B.y();
  const double tau_roll = p_.roll_p * e_roll + p_.roll_i * i_roll - p_.roll_d * w_B.x();

  // Yaw PD.
  double e_yaw = yaw_ref - yaw;
  if (p_.wrap_yaw_error) e_yaw = WrapAngle(e_yaw);
  const double tau_yaw = p_.yaw_p * e_yaw - p_.yaw_d * w_B.z();
  return Vector3d(tau_roll, tau_pitch, tau_yaw);
}

AttitudeSetpoint SimulinkPositionLoop(const PidParams& p, const VehicleParams& model, double thrust_limit,
                                      const State& x, const Vector3d& euler, const Vector3d& p_ref) {
  const double yaw = euler.z();
  const Vector3d v_B = x.q_IB.conjugate() * x.v_I;

  // XY: position error rotated into the heading frame, saturated, PD → attitude references.
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double dx = p_ref.x() - x.p_I.x(), dy = p_ref.y() - x.p_I.y();
  const double lim = p.xy_error_limit;
  const double e_x = std::clamp(c * dx + s * dy, -lim, lim);
  const double e_y = std::clamp(-s * dx + c * dy, -lim, lim);
  AttitudeSetpoint out;
  out.pitch = -p.xy_p * e_x + p.xy_d * v_B.x();
  out.roll = p.xy_p * e_y - p.xy_d * v_B.y();

  // Altitude PD with hover feed-forward w0 = −m g (signed force, negative = up), saturated;
  // the thrust magnitude is F = −f_signed.
  const double w0 = -model.mass * model.gravity;
  const double f_signed =
      std::clamp(p.z_p * (p_ref.z() - x.p_I.z()) - p.z_d * x.v_I.z() + w0, -thrust_limit, thrust_limit);
  out.thrust = -f_signed;
  return out;
}

Wrench PidController::Step(double /*t*/, const State& x, const FlatOutput& ref) {
  const Vector3d euler = EulerZyxFromQuaternion(x.q_IB);  // (roll, pitch, yaw)
  const AttitudeSetpoint sp = SimulinkPositionLoop(params_, model_, thrust_limit_, x, euler, ref.p_I);
  // Q2Ts (the inverse allocation of the model's geometry: Simulink's 0.25, 103.5736 and 5.66592
  // are its entries for the Mambo) is the engine's allocator.
  Wrench out;
  out.thrust = sp.thrust;
  out.tau_B = attitude_.Torque(euler, x.w_B, sp.roll, sp.pitch, ref.yaw);
  return out;
}

}  // namespace mambosim

namespace mambosim {

void VisitPidParams(Archive& a, PidParams& p) {
  a.Section("xy", [&p](Archive& s) {
    s.Number("p", p.xy_p, kAnyNumber, true, {"rad/m", "heading-frame position error to attitude command"});
    s.Number("d", p.xy_d, kAnyNumber, true, {"rad/(m/s)", "body-frame velocity to attitude command"});
    s.Number("error_limit", p.xy_error_limit, kPositive, true, {"m", "saturation of each heading-frame position error"});
  }, true, {"", "the horizontal position loop (heading frame)"});
  a.Section("pitch", [&p](Archive& s) {
    s.Number("p", p.pitch_p, kAnyNumber, true, {"N·m/rad", "pitch proportional gain"});
    s.Number("i", p.pitch_i, kAnyNumber, true, {"N·m/(rad·s)", "pitch integral gain"});
    s.Number("d", p.pitch_d, kAnyNumber, true, {"N·m/(rad/s)", "pitch rate gain"});
  }, true, {"", "the pitch attitude PID"});
  a.Section("roll", [&p](Archive& s) {
    s.Number("p", p.roll_p, kAnyNumber, true, {"N·m/rad", "roll proportional gain"});
    s.Number("i", p.roll_i, kAnyNumber, true, {"N·m/(rad·s)", "roll integral gain"});
    s.Number("d", p.roll_d, kAnyNumber, true, {"N·m/(rad/s)", "roll rate gain"});
  }, true, {"", "the roll attitude PID"});
  a.Section("integrator", [&p](Archive& s) {
    s.Number("limit", p.integrator_limit, kPositive, true, {"rad·s", "clamp of both attitude integrators"});
    s.Number("anti_windup_gain", p.anti_windup_gain, kNonNegative, true,
             {"", "feedback of the delayed integrator output"});
  }, true, {"", "the attitude integrators"});
  a.Section("yaw", [&p](Archive& s) {
    s.Number("p", p.yaw_p, kAnyNumber, true, {"N·m/rad", "yaw proportional gain"});
    s.Number("d", p.yaw_d, kAnyNumber, true, {"N·m/(rad/s)", "yaw rate gain"});
    s.Bool("wrap_error", p.wrap_yaw_error, true, {"", "wrap the yaw error to (−π, π] (Simulink does not)"});
  }, true, {"", "the yaw PD"});
  a.Section("altitude", [&p](Archive& s) {
    s.Number("p", p.z_p, kAnyNumber, true, {"N/m", "altitude proportional gain"});
    s.Number("d", p.z_d, kAnyNumber, true, {"N/(m/s)", "vertical velocity gain"});
    s.Number("thrust_limit_fraction", p.thrust_limit_fraction, Bounds{0.0, 1.0, true, false}, true,
             {"", "|F| ≤ 4 · fraction · the largest rotor thrust"});
  }, true, {"", "the altitude PD"});
}

}  // namespace mambosim
