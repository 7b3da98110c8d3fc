#pragma once
/// Many vehicles of one plant integrated together (docs/stepping.md, "The batched plant"): the
/// equations of CalcTimeDerivatives (rigid body on the quaternion, first-order motor lag, the
/// rotor speed → thrust and torque map, gravity, a constant external force and torque and linear
/// drag relative to a constant wind) laid out as a structure of arrays over the vehicles, so the
/// compiler vectorises the loop over vehicles, and integrated by classical RK4 with a fixed
/// number of steps per control period. The arithmetic is the scalar model's, reordered only
/// where a division became a product with the reciprocal: a test pins the derivative to
/// CalcTimeDerivatives (test_batch_plant).

#include <array>
#include <cstddef>
#include <vector>

#include <mambosim/model/vehicle.h>

namespace mambosim {

/// The constant loads the batched plant supports (the engine's DisturbanceOptions without a
/// wind field): d.force_I = force_I − drag_coefficient (v_I − wind_I), d.torque_B = torque_B.
struct BatchLoads {
  Vector3d force_I = Vector3d::Zero();   // N
  Vector3d torque_B = Vector3d::Zero();  // N·m
  Vector3d wind_I = Vector3d::Zero();    // m/s
  double drag_coefficient = 0.0;         // N/(m/s)
};

class BatchPlant {
 public:
  /// Vehicles are processed in blocks of this many (the loops the compiler vectorises).
  static constexpr int kBlock = 16;
  /// The state's components, in the engine's layout (sim/engine.h): p v q(w x y z) w rotor.
  static constexpr int kComponents = 17;

  /// `n` vehicles of `plant`, all at rest at the origin with zero commands. The plant's inertia
  /// must be diagonal (principal axes, every shipped vehicle) and its thrust coefficient > 0.
  BatchPlant(const VehicleParams& plant, const BatchLoads& loads, std::size_t n);

  std::size_t size() const { return n_; }
  const VehicleParams& plant() const { return plant_; }
  bool with_rotors() const { return with_rotors_; }

  /// Vehicle i's state (the quaternion as stored: normalise with Normalise).
  State Get(std::size_t i) const;
  void Set(std::size_t i, const State& x);
  /// The held (already clamped) motor command of vehicle i until the next Hold.
  void Hold(std::size_t i, const Vector4d& cmd);
  /// Vehicle i's quaternion divided by its norm (what the engine does to its observed state).
  void Normalise(std::size_t i);

  /// Integrates the vehicles [begin, end) whose `active` flag is set (all when null) over
  /// `period` by `substeps` classical RK4 steps under their held commands; the others are left
  /// as they are. Thread-safe for disjoint ranges.
  void Advance(std::size_t begin, std::size_t end, double period, int substeps, const unsigned char* active = nullptr);

  /// The derivative of vehicle i's state under its held command (the engine's layout), from the
  /// same block kernel Advance uses: what test_batch_plant compares with CalcTimeDerivatives.
  std::array<double, kComponents> Derivative(std::size_t i) const;

 private:
  struct Coefficients {
    double b, c, inv_mass, gravity, inv_tau;
    double inv_J[3], J[3];
    double neg_dy[4], dx[4], sk[4];  // rotor i's torque per thrust (−D_y, D_x) and per ω² (s k)
    double force[3], torque[3], wind[3], drag;
  };
  using Block = double[kComponents][kBlock];
  static void Rhs(const Coefficients& c, bool with_rotors, const Block& y, const double (&w_cmd)[4][kBlock], Block& dy);
  void Load(std::size_t begin, std::size_t m, Block& y, double (&w_cmd)[4][kBlock]) const;

  VehicleParams plant_;
  Coefficients k_;
  bool with_rotors_;
  std::size_t n_;
  // Component j of vehicle i at y_[j * n_ + i]; the held commands' rotor speeds likewise.
  std::vector<double> y_, w_cmd_;
};

}  // namespace mambosim
