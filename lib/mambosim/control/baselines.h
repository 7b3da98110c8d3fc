#pragma once
/// The geometric baselines' registry entries (se3, mellinger, indi; docs/design.md §5.3): the
/// registry holds them from its start, so they are selectable like any registered type.

#include <vector>

#include <mambosim/control/registry.h>

namespace mambosim {

/// The registrations of se3, mellinger and indi, their keys declared by VisitSe3Params,
/// VisitMellingerParams and VisitIndiParams.
std::vector<ControllerRegistration> BaselineControllerRegistrations();

}  // namespace mambosim
