#pragma once
/// The reference types a scenario's `reference.type` names: one registration line each, with its
/// name, doc line, parameter struct, the visit declaring the struct's keys (schema/archive.h) and
/// the Reference it makes. ReferenceParams, the `reference` section as configured, is the variant
/// of the registered structs; the alternative it holds is its type. Reading, resolved.yaml, the
/// configuration reference (docs/configuration.md) and building all go through kReferenceTypes.
///
/// A new reference: its class and parameter struct with `Visit<Name>Params` beside it, and one line
/// below.

#include <cstddef>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <variant>
#include <vector>

#include <mambosim/schema/archive.h>
#include <mambosim/trajectory/min_snap.h>
#include <mambosim/trajectory/reference.h>

namespace mambosim {

/// One reference type: its `type:` name, what it is (one line), the visit declaring the keys of
/// its parameters P, and the maker of its Reference (std::invalid_argument on parameters it
/// cannot fly).
template <class P>
struct ReferenceType {
  using Params = P;
  const char* name;
  const char* doc;
  void (*visit)(Archive&, P&);
  std::unique_ptr<Reference> (*make)(const P&);
};

/// The maker of a Reference class R constructed from its parameters.
template <class R, class P>
std::unique_ptr<Reference> MakeReferenceOf(const P& p) {
  return std::make_unique<R>(p);
}

/// Every reference type, in the order the configuration reference lists them.
inline constexpr std::tuple kReferenceTypes{
    ReferenceType<HoverParams>{"hover", "a fixed point and heading", VisitHoverParams,
                               MakeReferenceOf<HoverReference>},
    ReferenceType<StepParams>{"step", "hover at `position`, then the step added at `step_time`", VisitStepParams,
                              MakeReferenceOf<StepReference>},
    ReferenceType<LemniscateParams>{"lemniscate", "the paper's benchmark figure eight", VisitLemniscateParams,
                                    MakeReferenceOf<LemniscateReference>},
    ReferenceType<CircleParams>{"circle", "a horizontal circle with a constant yaw rate", VisitCircleParams,
                                MakeReferenceOf<CircleReference>},
    ReferenceType<WaypointParams>{"waypoints", "minimum-snap polynomials through waypoints, minimum-jerk yaw (below)",
                                  VisitWaypointParams, MakeReferenceOf<WaypointReference>},
};

namespace detail {
template <class Types>
struct ParamsVariant;
template <class... P>
struct ParamsVariant<std::tuple<ReferenceType<P>...>> {
  using type = std::variant<P...>;
};
}  // namespace detail

/// The `reference` section: one registered type's parameters (the alternative is the type),
/// edited in code as `std::get<LemniscateParams>(config.reference).amplitude = 1.0`.
using ReferenceParams = detail::ParamsVariant<std::remove_const_t<decltype(kReferenceTypes)>>::type;

/// The registered types' names, in the table's order (ReferenceParams' alternatives').
const std::vector<const char*>& ReferenceTypeNames();
/// The doc line of the type at `index` (ReferenceParams::index()).
const char* ReferenceTypeDoc(std::size_t index);
/// The type name of `p`'s alternative.
const char* ReferenceTypeName(const ReferenceParams& p);
/// The default parameters of the type at `index` (< ReferenceTypeNames().size()).
ReferenceParams DefaultReferenceParams(std::size_t index);
/// The `reference` section's keys: `type`, a registered name (reading a different one makes `p`
/// that type's defaults), then the keys of `p`'s type, declared by its visit.
void VisitReferenceParams(Archive& a, ReferenceParams& p);
/// The Reference `p` describes, by its type's maker (std::invalid_argument on bad data: a waypoint
/// plan that cannot be solved).
std::unique_ptr<Reference> MakeReference(const ReferenceParams& p);

}  // namespace mambosim
