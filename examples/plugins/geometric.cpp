// The geometric controller (geometric_scalar.h, a mambosim::Controller as a library user writes
// one in C++) exported as a plugin the installed CLI loads: these lines are all the C++ layer
// <mambosim/plugin_cpp.h> asks for.
//
//   c++ -O2 -std=c++17 -shared -fPIC -I<prefix>/include -I/usr/include/eigen3 geometric.cpp -o libgeometric_cpp.so
#include <memory>

#include <mambosim/plugin_cpp.h>

#include "geometric_scalar.h"

namespace {

std::unique_ptr<mambosim::Controller> MakeGeometric(const mambosim::plugin::Args& a) {
  return std::make_unique<example::GeometricScalar>(a.param("position_omega"), a.param("position_zeta"),
                                                    a.param("attitude_omega"), a.param("attitude_zeta"), a.model,
                                                    a.param("altitude_ki"), a.control_period);
}

}  // namespace

MAMBOSIM_PLUGIN_CONTROLLERS(mambosim::plugin::Describe<MakeGeometric>("geometric_cpp", example::kGeometricParams))
