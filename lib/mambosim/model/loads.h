#pragma once
/// Loads on the body beyond the rotors' own wrench (docs/design.md §2, §11): each effect is a
/// LoadElement whose force (in I) and torque (in B) the engine's right-hand side sums, in order,
/// into the Disturbance the rigid-body derivatives take.

#include <memory>
#include <vector>

#include <mambosim/model/aerodynamics.h>
#include <mambosim/model/ground.h>
#include <mambosim/model/vehicle.h>

namespace mambosim {

/// What a load element sees at one right-hand-side evaluation.
struct LoadContext {
  double t;                       // s
  const State& x;                 // the integrator's state (q not normalised)
  const Vector3d& wind_I;         // m/s, the wind at the vehicle
  const Matrix3d* R_IB;           // of q/|q|; set when some element uses_attitude()
  const Vector4d* rotor_speed;    // rad/s, the speeds the plant uses; set likewise
};

/// One effect on the body: adds its force and torque.
class LoadElement {
 public:
  virtual ~LoadElement() = default;
  /// Adds this element's force (in I) and torque (in B) to `d`.
  virtual void AddTo(const LoadContext& c, Disturbance& d) const = 0;
  /// It reads c.R_IB and c.rotor_speed.
  virtual bool uses_attitude() const = 0;
};

/// Rotor drag, induced inflow, blade flapping and quadratic body drag (CalcAerodynamics), on the
/// air-relative velocity.
class AerodynamicLoad final : public LoadElement {
 public:
  AerodynamicLoad(const VehicleParams& plant, const AeroParams& aero) : plant_(plant), aero_(aero) {}
  void AddTo(const LoadContext& c, Disturbance& d) const override;
  bool uses_attitude() const override { return true; }

 private:
  VehicleParams plant_;
  AeroParams aero_;
};

/// The Cheeseman–Bennett thrust gain near the ground (CalcGroundEffect).
class GroundEffectLoad final : public LoadElement {
 public:
  GroundEffectLoad(const VehicleParams& plant, const GroundPlane& ground) : plant_(plant), ground_(ground) {}
  void AddTo(const LoadContext& c, Disturbance& d) const override;
  bool uses_attitude() const override { return true; }

 private:
  VehicleParams plant_;
  GroundPlane ground_;
};

/// Hunt–Crossley contact of the four feet with the ground plane (CalcGroundContact).
class ContactLoad final : public LoadElement {
 public:
  explicit ContactLoad(const GroundPlane& ground) : ground_(ground) {}
  void AddTo(const LoadContext& c, Disturbance& d) const override;
  bool uses_attitude() const override { return false; }

 private:
  GroundPlane ground_;
};

/// The elements `aero` and `ground` switch on, in the order their loads are summed
/// (aerodynamics, ground effect, contact).
std::vector<std::unique_ptr<LoadElement>> MakeLoadElements(const VehicleParams& plant, const AeroParams* aero,
                                                           const GroundPlane* ground);

}  // namespace mambosim
