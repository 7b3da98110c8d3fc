#include <mambosim/model/loads.h>

namespace mambosim {

void AerodynamicLoad::AddTo(const LoadContext& c, Disturbance& d) const {
  const Matrix3d& R_IB = *c.R_IB;
  const AeroWrench a = CalcAerodynamics(plant_, aero_, R_IB.transpose() * (c.x.v_I - c.wind_I), c.x.w_B, *c.rotor_speed);
  d.force_I += R_IB * a.f_B;
  d.torque_B += a.tau_B;
}

void GroundEffectLoad::AddTo(const LoadContext& c, Disturbance& d) const {
  const GroundEffectWrench ge = CalcGroundEffect(plant_, ground_, c.x, *c.rotor_speed);
  d.force_I += *c.R_IB * ge.f_B;
  d.torque_B += ge.tau_B;
}

void ContactLoad::AddTo(const LoadContext& c, Disturbance& d) const {
  const ContactWrench w = CalcGroundContact(ground_, c.x);
  d.force_I += w.f_I;
  d.torque_B += w.tau_B;
}

std::vector<std::unique_ptr<LoadElement>> MakeLoadElements(const VehicleParams& plant, const AeroParams* aero,
                                                           const GroundPlane* ground) {
  std::vector<std::unique_ptr<LoadElement>> elements;
  if (aero) elements.push_back(std::make_unique<AerodynamicLoad>(plant, *aero));
  if (ground && ground->ground_effect) elements.push_back(std::make_unique<GroundEffectLoad>(plant, *ground));
  if (ground) elements.push_back(std::make_unique<ContactLoad>(*ground));
  return elements;
}

}  // namespace mambosim
