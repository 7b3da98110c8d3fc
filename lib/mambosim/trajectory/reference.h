#pragma once
/// References: what a controller is asked to follow (docs/design.md §4). Each returns the flat outputs
/// analytically at any t. Each is configured by a parameter struct beside it, whose keys its visit
/// declares once (schema/archive.h); trajectory/reference_types.h registers them by `type:` name.

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include <mambosim/schema/archive.h>

namespace mambosim {

using Eigen::Vector3d;

/// Flat outputs of a quadrotor at one instant: position and its derivatives in I, yaw and yaw rate.
struct FlatOutput {
  Vector3d p_I = Vector3d::Zero();  // m
  Vector3d v_I = Vector3d::Zero();  // m/s
  Vector3d a_I = Vector3d::Zero();  // m/s²
  Vector3d j_I = Vector3d::Zero();  // m/s³
  Vector3d s_I = Vector3d::Zero();  // m/s⁴
  double yaw = 0.0;                 // rad
  double yaw_rate = 0.0;            // rad/s
  double yaw_accel = 0.0;           // rad/s²
};

/// Where the thrust per unit mass ‖g e3 − a_I(t)‖ a reference needs is least and largest (m/s², at
/// t in s), as a reference built of polynomial pieces can tell exactly (Reference::SpecificThrustExtremes).
struct SpecificThrustExtremes {
  double t_min = 0.0, min = 0.0;  // s, m/s²
  double t_max = 0.0, max = 0.0;  // s, m/s²
};
class Reference {
 public:
  virtual ~Reference() = default;
  /// Flat outputs at time t (s); t before 0 or past the end holds the boundary value.
  virtual FlatOutput Evaluate(double t) const = 0;
  /// A short name for logs ("hover", "lemniscate", ...).
  virtual std::string Name() const = 0;
  /// The extremes of ‖g e3 − a_I‖ over [0, duration] that samples at the control rate can miss
  /// (pieces shorter than a control period), found from the polynomials themselves, for the
  /// references made of them; nothing (the default) for the analytic ones, whose samples suffice.
  virtual std::optional<SpecificThrustExtremes> PieceThrustExtremes(double gravity, double duration) const {
    static_cast<void>(gravity);
    static_cast<void>(duration);
    return std::nullopt;
  }
};

/// The `hover` reference: a point and a heading.
struct HoverParams {
  Vector3d position_I = Vector3d(0.0, 0.0, -1.0);  // m
  double yaw = 0.0;                                // rad
};

/// HoverParams' keys: name, bounds, unit and doc line, once.
void VisitHoverParams(Archive& a, HoverParams& p);

/// A fixed point with fixed yaw.
class HoverReference final : public Reference {
 public:
  HoverReference(const Vector3d& p_I, double yaw);
  explicit HoverReference(const HoverParams& p) : HoverReference(p.position_I, p.yaw) {}
  FlatOutput Evaluate(double t) const override;
  std::string Name() const override { return "hover"; }

 private:
  Vector3d p_I_;
  double yaw_;
};

/// The `step` reference: a hover, then a step in position and heading.
struct StepParams {
  Vector3d position_I = Vector3d(0.0, 0.0, -1.0);  // m, the start
  double yaw = 0.0;                                // rad, at the start
  Vector3d step_I = Vector3d::Zero();              // m, added at step_time
  double step_yaw = 0.0;                           // rad, added at step_time
  double step_time = 1.0;                          // s
};

/// StepParams' keys, once.
void VisitStepParams(Archive& a, StepParams& p);

/// Hover at `from`, then jump to `from + delta` (and yaw + yaw_delta) at t ≥ step_time.
class StepReference final : public Reference {
 public:
  StepReference(const Vector3d& p_I, double yaw, const Vector3d& delta_p_I, double delta_yaw,
                double step_time);
  explicit StepReference(const StepParams& p)
      : StepReference(p.position_I, p.yaw, p.step_I, p.step_yaw, p.step_time) {}
  FlatOutput Evaluate(double t) const override;
  std::string Name() const override { return "step"; }

 private:
  Vector3d p_I_, delta_p_I_;
  double yaw_, delta_yaw_, step_time_;
};

/// The `lemniscate` reference (the paper's benchmark figure eight).
struct LemniscateParams {
  Vector3d center_I = Vector3d(0.0, 0.0, -1.0);  // m; center_I.z() is z0
  double amplitude = 1.5;         // A, m
  double frequency = 0.5;         // ω, rad/s
  double z_amplitude = 0.3;       // Az, m
  double z_frequency = 0.6;       // ωz, rad/s
  double yaw = 0.0;               // rad, constant heading
};

/// LemniscateParams' keys, once.
void VisitLemniscateParams(Archive& a, LemniscateParams& p);

/// The paper's benchmark: x = cx + A sin(ωt), y = cy + A sin(ωt) cos(ωt), z = z0 + Az sin(ωz t).
class LemniscateReference final : public Reference {
 public:
  explicit LemniscateReference(const LemniscateParams& p) : p_(p) {}
  FlatOutput Evaluate(double t) const override;
  std::string Name() const override { return "lemniscate"; }

 private:
  LemniscateParams p_;
};

/// The `circle` reference: a horizontal circle with a constant yaw rate.
struct CircleParams {
  Vector3d center_I = Vector3d(0.0, 0.0, -1.0);  // m
  double radius = 1.0;            // m
  double frequency = 0.5;         // rad/s (positive: clockwise seen from above in NED)
  double phase = 0.0;             // rad
  double yaw = 0.0;               // rad, initial heading
  double yaw_rate = 0.0;          // rad/s, constant yaw rate
};

/// CircleParams' keys, once.
void VisitCircleParams(Archive& a, CircleParams& p);

/// A horizontal circle x = cx + R cos(ωt+φ), y = cy + R sin(ωt+φ), with yaw = ψ0 + ψ̇ t.
class CircleReference final : public Reference {
 public:
  explicit CircleReference(const CircleParams& p) : p_(p) {}
  FlatOutput Evaluate(double t) const override;
  std::string Name() const override { return "circle"; }

 private:
  CircleParams p_;
};

}  // namespace mambosim
