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

const mambosim_param kParams[] = {{"position_omega", 2.0, 0.1, 50.0},
                                  {"position_zeta", 0.9, 0.1, 5.0},
                                  {"attitude_omega", 20.0, 1.0, 200.0},
                                  {"attitude_zeta", 0.8, 0.1, 5.0},
                                  {"altitude_ki", 0.0, 0.0, 100.0}};

}  // namespace

MAMBOSIM_PLUGIN_CONTROLLERS(mambosim::plugin::Describe<MakeGeometric>("geometric_cpp", kParams))
