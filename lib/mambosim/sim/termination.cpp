#include <mambosim/sim/termination.h>

#include <algorithm>
#include <array>

#include <fmt/format.h>

namespace mambosim {

void VisitTerminationBounds(Archive& a, TerminationBounds& b) {
  a.Number("max_position", b.max_position, kPositive, false, {"m", "|p_I| beyond it: diverged"});
  a.Number("max_speed", b.max_speed, kPositive, false, {"m/s", "|v_I| beyond it: diverged"});
  a.Number("max_rate", b.max_rate, kPositive, false, {"rad/s", "|w_B| beyond it: diverged"});
  a.OptionalNumber("ground_z", b.ground_z, kAnyNumber,
                   {"m", "the ground plane (NED: z > ground_z is a ground strike); ~ = none"});
}

namespace {

// Why a state passes the bounds, if it does.
std::optional<RunEnd> CheckBounds(const State& x, const TerminationBounds& b) {
  const bool finite = x.p_I.allFinite() && x.v_I.allFinite() && x.q_IB.coeffs().allFinite() &&
                      x.w_B.allFinite() && x.rotor_speed.allFinite();
  if (!finite) return RunEnd{RunStatus::kDiverged, "non-finite state"};
  if (x.p_I.norm() > b.max_position)
    return RunEnd{RunStatus::kDiverged, fmt::format("|p| = {:.3g} m > {:.3g} m", x.p_I.norm(), b.max_position)};
  if (x.v_I.norm() > b.max_speed)
    return RunEnd{RunStatus::kDiverged, fmt::format("|v| = {:.3g} m/s > {:.3g} m/s", x.v_I.norm(), b.max_speed)};
  if (x.w_B.norm() > b.max_rate)
    return RunEnd{RunStatus::kDiverged, fmt::format("|w| = {:.3g} rad/s > {:.3g} rad/s", x.w_B.norm(), b.max_rate)};
  if (b.ground_z && x.p_I.z() > *b.ground_z)
    return RunEnd{RunStatus::kCrashed, fmt::format("ground strike: z = {:.4g} m > {:.4g} m", x.p_I.z(), *b.ground_z)};
  return std::nullopt;
}

}  // namespace

TerminationMonitor::TerminationMonitor(const TerminationBounds& bounds, const GroundPlane* ground)
    : bounds_(bounds) {
  if (ground) {
    ground_ = *ground;
    bounds_.ground_z.reset();  // the plane is a surface to stand on
  }
}

std::optional<RunEnd> TerminationMonitor::Check(const State& xs, double t_s) {
  if (auto end = CheckBounds(xs, bounds_)) return end;
  if (!ground_) return std::nullopt;
  if (xs.p_I.z() > ground_->z)
    return RunEnd{RunStatus::kCrashed,
                  fmt::format("the body hit the ground: z = {:.4g} m > {:.4g} m", xs.p_I.z(), ground_->z)};
  std::optional<RunEnd> end;
  for (int f = 0; f < 4; ++f) {
    const FootState fs = CalcFoot(*ground_, xs, f);
    const bool contact = fs.penetration > 0.0;
    const auto i = static_cast<std::size_t>(f);
    if (contact && !foot_contact_[i] && feet_known_) {
      // Touch-down inside the last period: its speed is the approach speed before (or, if the
      // contact had already slowed it, after) the touch.
      const double impact = std::max(foot_rate_[i], fs.penetration_rate);
      if (impact > ground_->crash_speed && !end) {
        end = RunEnd{RunStatus::kCrashed, fmt::format("hard impact: foot {} hit the ground at {:.3g} m/s > "
                                                      "crash_speed {:.3g} m/s", f + 1, impact, ground_->crash_speed)};
      }
      touchdown_speed_ = impact;
      touchdown_time_ = t_s;
    }
    foot_contact_[i] = contact;
    foot_rate_[i] = fs.penetration_rate;
  }
  feet_known_ = true;
  return end;
}

std::optional<RunEnd> TerminationMonitor::AtEnd() const {
  if (!ground_ || std::none_of(foot_contact_.begin(), foot_contact_.end(), [](bool c) { return c; })) return std::nullopt;
  return RunEnd{RunStatus::kLanded,
                touchdown_time_ >= 0.0 ? fmt::format("on the ground at the end (touched down at t = {:.4f} s at {:.3g} m/s)",
                                                     touchdown_time_, touchdown_speed_)
                                       : std::string("on the ground at the end (never airborne)")};
}

}  // namespace mambosim
