#pragma once
/// Geometric tracking control on SE(3) (Lee, Leok & McClamroch, "Geometric tracking control of a
/// quadrotor UAV on SE(3)", CDC 2010), docs/design.md §5.3: position and velocity errors give the
/// desired force A, whose direction and the heading give R_d; f = −A·R e3 and
/// M = −k_R e_R − k_Ω e_Ω + Ω × JΩ − J(Ω̂ Rᵀ R_d Ω_d − Rᵀ R_d Ω̇_d), with Ω_d and Ω̇_d the exact
/// derivatives of R_d along the closed loop (Ȧ and Ä from the model's acceleration and jerk).

#include <mambosim/control/geometric.h>

namespace mambosim {

struct Se3Params {
  TrackingGains gains;
};

/// Declares the controller section's keys: `params:` holding the gains (VisitTrackingGains).
void VisitSe3Params(Archive& a, Se3Params& p);

class Se3Controller final : public TrackingController {
 public:
  Se3Controller(const Se3Params& params, const VehicleParams& model);
  Wrench Step(double t, const State& x, const FlatOutput& ref) override;
  std::string Name() const override { return "se3"; }
};

}  // namespace mambosim
