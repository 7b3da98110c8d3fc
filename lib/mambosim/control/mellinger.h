#pragma once
/// Mellinger & Kumar, "Minimum snap trajectory generation and control for quadrotors" (ICRA 2011),
/// docs/design.md §5.3: F_des = −K_p e_p − K_v e_v − m g e3 + m r̈_T, u1 = −F_des·z_B, R_des from
/// F_des and the heading, e_R = ½ vee(R_desᵀ R − Rᵀ R_des), e_ω = ω − ω_des with ω_des the
/// differential-flatness feed-forward of the body rates (the reference's jerk), and
/// M = −K_R e_R − K_ω e_ω.

#include <mambosim/control/geometric.h>

namespace mambosim {

struct MellingerParams {
  TrackingGains gains;
};

/// Declares the controller section's keys: `params:` holding the gains (VisitTrackingGains).
void VisitMellingerParams(Archive& a, MellingerParams& p);

/// desired(): R_des and ω_des of the last Step (w_dot_B unused, zero).
class MellingerController final : public TrackingController {
 public:
  MellingerController(const MellingerParams& params, const VehicleParams& model);
  Wrench Step(double t, const State& x, const FlatOutput& ref) override;
  std::string Name() const override { return "mellinger"; }
};

}  // namespace mambosim
