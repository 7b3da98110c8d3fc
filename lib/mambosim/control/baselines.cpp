#include <mambosim/control/baselines.h>

#include <mambosim/control/indi.h>
#include <mambosim/control/mellinger.h>
#include <mambosim/control/se3.h>

namespace mambosim {

std::vector<ControllerRegistration> BaselineControllerRegistrations() {
  std::vector<ControllerRegistration> out;
  out.push_back(MakeControllerRegistration<Se3Params>(
      "se3", "geometric tracking control on SE(3), Lee, Leok & McClamroch 2010 (docs/design.md §5.3)", VisitSe3Params,
      [](const Se3Params& p, const ControllerContext& c) { return std::make_unique<Se3Controller>(p, c.model); }));
  out.push_back(MakeControllerRegistration<MellingerParams>(
      "mellinger", "Mellinger & Kumar 2011, with the flatness feed-forward of the body rates (docs/design.md §5.3)",
      VisitMellingerParams, [](const MellingerParams& p, const ControllerContext& c) {
        return std::make_unique<MellingerController>(p, c.model);
      }));
  out.push_back(MakeControllerRegistration<IndiParams>(
      "indi", "incremental nonlinear dynamic inversion of the attitude under a flatness outer loop (docs/design.md §5.3)",
      VisitIndiParams,
      [](const IndiParams& p, const ControllerContext& c) { return std::make_unique<IndiController>(p, c.model); }));
  return out;
}

}  // namespace mambosim
