#include <mambosim/trajectory/reference.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace mambosim {
namespace {

// Derivatives 0..4 of sin(w t + phi), scaled by amp.
std::array<double, 5> SinDerivatives(double amp, double w, double phi, double t) {
  const double s = std::sin(w * t + phi), c = std::cos(w * t + phi);
  const double w2 = w * w;
  return {amp * s, amp * w * c, -amp * w2 * s, -amp * w2 * w * c, amp * w2 * w2 * s};
}

}  // namespace

void VisitHoverParams(Archive& a, HoverParams& p) {
  a.Vec3("position", p.position_I, kAnyNumber, true, {"m", "the point held, in I (NED)"});
  a.Angle("yaw_deg", p.yaw, kAnyNumber, false, {"deg", "heading"});
}

void VisitStepParams(Archive& a, StepParams& p) {
  a.Vec3("position", p.position_I, kAnyNumber, true, {"m", "the start, in I (NED)"});
  a.Angle("yaw_deg", p.yaw, kAnyNumber, false, {"deg", "heading at the start"});
  a.Vec3("step", p.step_I, kAnyNumber, false, {"m", "added to the position at step_time"});
  a.Angle("step_yaw_deg", p.step_yaw, kAnyNumber, false, {"deg", "added to the heading at step_time"});
  a.Number("step_time", p.step_time, kNonNegative, true, {"s", "when the step is taken"});
}

void VisitLemniscateParams(Archive& a, LemniscateParams& p) {
  a.Vec3("center", p.center_I, kAnyNumber, true,
         {"m", "[cx, cy, z0]: x = cx + A sin ωt, y = cy + A sin ωt cos ωt, z = z0 + Az sin ωz t"});
  a.Number("amplitude", p.amplitude, kNonNegative, true, {"m", "A"});
  a.Number("frequency", p.frequency, kNonNegative, true, {"rad/s", "ω"});
  a.Number("z_amplitude", p.z_amplitude, kNonNegative, true, {"m", "Az"});
  a.Number("z_frequency", p.z_frequency, kNonNegative, true, {"rad/s", "ωz"});
  a.Angle("yaw_deg", p.yaw, kAnyNumber, false, {"deg", "constant heading"});
}

void VisitCircleParams(Archive& a, CircleParams& p) {
  a.Vec3("center", p.center_I, kAnyNumber, true, {"m", "centre: x = cx + R cos(ωt + φ), y = cy + R sin(ωt + φ)"});
  a.Number("radius", p.radius, kNonNegative, true, {"m", "R"});
  a.Number("frequency", p.frequency, kAnyNumber, true, {"rad/s", "ω (positive: clockwise seen from above)"});
  a.Angle("phase_deg", p.phase, kAnyNumber, false, {"deg", "φ"});
  a.Angle("yaw_deg", p.yaw, kAnyNumber, false, {"deg", "initial heading"});
  a.Angle("yaw_rate_deg", p.yaw_rate, kAnyNumber, false, {"deg/s", "constant yaw rate"});
}

HoverReference::HoverReference(const Vector3d& p_I, double yaw) : p_I_(p_I), yaw_(yaw) {}

FlatOutput HoverReference::Evaluate(double /*t*/) const {
  FlatOutput f;
  f.p_I = p_I_;
  f.yaw = yaw_;
  return f;
}

StepReference::StepReference(const Vector3d& p_I, double yaw, const Vector3d& delta_p_I,
                             double delta_yaw, double step_time)
    : p_I_(p_I), delta_p_I_(delta_p_I), yaw_(yaw), delta_yaw_(delta_yaw), step_time_(step_time) {}

FlatOutput StepReference::Evaluate(double t) const {
  FlatOutput f;
  const bool after = t >= step_time_;
  f.p_I = after ? Vector3d(p_I_ + delta_p_I_) : p_I_;
  f.yaw = after ? yaw_ + delta_yaw_ : yaw_;
  return f;
}

FlatOutput LemniscateReference::Evaluate(double t_in) const {
  const double t = std::max(t_in, 0.0);
  // x = A sin(ωt); y = A sin(ωt) cos(ωt) = (A/2) sin(2ωt); z = z0 + Az sin(ωz t).
  const auto x = SinDerivatives(p_.amplitude, p_.frequency, 0.0, t);
  const auto y = SinDerivatives(0.5 * p_.amplitude, 2.0 * p_.frequency, 0.0, t);
  const auto z = SinDerivatives(p_.z_amplitude, p_.z_frequency, 0.0, t);
  FlatOutput f;
  Vector3d* out[5] = {&f.p_I, &f.v_I, &f.a_I, &f.j_I, &f.s_I};
  for (int k = 0; k < 5; ++k) *out[k] = Vector3d(x[k], y[k], z[k]);
  f.p_I += p_.center_I;
  f.yaw = p_.yaw;
  return f;
}

FlatOutput CircleReference::Evaluate(double t_in) const {
  const double t = std::max(t_in, 0.0);
  const auto x = SinDerivatives(p_.radius, p_.frequency, p_.phase + 0.5 * M_PI, t);  // R cos
  const auto y = SinDerivatives(p_.radius, p_.frequency, p_.phase, t);               // R sin
  FlatOutput f;
  Vector3d* out[5] = {&f.p_I, &f.v_I, &f.a_I, &f.j_I, &f.s_I};
  for (int k = 0; k < 5; ++k) *out[k] = Vector3d(x[k], y[k], 0.0);
  f.p_I += p_.center_I;
  f.yaw = p_.yaw + p_.yaw_rate * t;
  f.yaw_rate = p_.yaw_rate;
  return f;
}

}  // namespace mambosim
