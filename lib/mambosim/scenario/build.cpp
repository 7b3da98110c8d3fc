// Building: the objects a configuration describes (config.h's Build* and Scenario's parts).
#include <mambosim/scenario/config.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

#include <mambosim/control/step_timeout.h>
#include <mambosim/math/so3.h>
#include <mambosim/model/mixer.h>

namespace mambosim {

VehicleParams BuildVehicle(const VehicleConfig& c) {
  VehicleParams v;
  v.mass = c.mass;
  v.inertia = c.inertia_diag.asDiagonal();
  const double xy = c.arm_length * std::sqrt(0.5);
  // X layout, FRD: 1 front-left, 2 front-right, 3 rear-right, 4 rear-left (docs/design.md §2 table;
  // the table's "front-left" is +x, −y).
  v.rotor_position_B = {Vector3d(xy, -xy, c.rotor_height), Vector3d(xy, xy, c.rotor_height),
                        Vector3d(-xy, xy, c.rotor_height), Vector3d(-xy, -xy, c.rotor_height)};
  v.spin = c.spin;
  // Simulink asbQuadcopter: b = Ct ρ A r², k = Cq ρ A r³ with A = π r².
  const double area = M_PI * c.rotor_radius * c.rotor_radius;
  v.thrust_coefficient = c.thrust_coefficient * c.air_density * area * c.rotor_radius * c.rotor_radius;
  v.torque_coefficient = c.torque_coefficient * c.air_density * area * std::pow(c.rotor_radius, 3);
  v.command_to_speed_sq = c.command_to_speed_sq;
  v.command_min = c.command_min;
  v.command_max = c.command_max;
  v.motor_time_constant = c.motor_time_constant;
  v.gravity = c.gravity;
  return v;
}

VehicleParams BuildPlant(const ScenarioConfig& c) { return ApplyMismatch(BuildVehicle(c.vehicle), c.plant_mismatch); }

VehicleParams BuildControllerModel(const VehicleParams& vehicle, const ModelOverride& o) {
  VehicleParams m = vehicle;
  if (o.mass) m.mass = *o.mass;
  if (o.inertia_diag) m.inertia = o.inertia_diag->asDiagonal();
  if (o.thrust_scale) {
    m.thrust_coefficient *= *o.thrust_scale;
    m.torque_coefficient *= *o.thrust_scale;
  }
  return m;
}

GroundPlane BuildGround(const ScenarioConfig& c) {
  if (!c.ground) throw std::invalid_argument("BuildGround: no ground section");
  if (!c.sim.termination.ground_z) throw std::invalid_argument("ground contact needs the plane: termination.ground_z is null");
  GroundPlane p;
  static_cast<GroundParams&>(p) = *c.ground;
  p.z = *c.sim.termination.ground_z;
  const double xy = c.vehicle.arm_length * std::sqrt(0.5);
  const double h = c.ground->foot_height;
  p.feet_B = {Vector3d(xy, -xy, h), Vector3d(xy, xy, h), Vector3d(-xy, xy, h), Vector3d(-xy, -xy, h)};
  p.rotor_radius = c.vehicle.rotor_radius;
  return p;
}

SimOptions BuildSimOptions(const ScenarioConfig& c) {
  SimOptions o = c.sim;
  o.environment.wind = c.wind;
  if (c.ground) o.environment.ground = BuildGround(c);
  return o;
}

Vector3d GroundStartPosition(const ScenarioConfig& c, const VehicleParams& plant, const Reference& flight) {
  const GroundPlane g = BuildGround(c);
  const Vector3d p0 = flight.Evaluate(0.0).p_I;
  const double foot_height = g.feet_B[0].z();
  return Vector3d(p0.x(), p0.y(), g.z - foot_height + RestingPenetration(g, plant.mass * plant.gravity));
}

ControllerMaker DesignController(const ControllerConfig& c, const ControllerContext& context) {
  const ControllerRegistration* r = FindRegisteredController(c.type);
  if (!r) throw std::invalid_argument(UnknownControllerMessage(c.type));
  return r->design(c.params, context);
}

std::unique_ptr<Controller> BuildController(const ControllerConfig& c, const ControllerContext& context) {
  return DesignController(c, context)();
}

State BuildInitialState(const ScenarioConfig& c, const VehicleParams& plant, const Reference& ref) {
  const InitialStateConfig& ic = c.initial_state;
  State x;
  if (ic.mode == InitialMode::kOnReference) {
    x = InitialStateOnReference(plant, ref, 0.0, c.sim.reference_attitude);
  } else if (ic.mode == InitialMode::kOnGround) {
    const FlatOutput f = ref.Evaluate(0.0);
    x.p_I = c.takeoff ? f.p_I : GroundStartPosition(c, plant, ref);
    x.q_IB = QuaternionFromEulerZyx(0.0, 0.0, f.yaw);
    x.rotor_speed = RotorSpeedFromCommand(plant, Vector4d::Constant(plant.command_min));
  } else {
    const FlatOutput f = ref.Evaluate(0.0);
    x.p_I = f.p_I;
    x.q_IB = QuaternionFromEulerZyx(0.0, 0.0, f.yaw);
    x.rotor_speed.setConstant(Hover(plant).rotor_speed);
  }
  x.p_I += ic.position_offset;
  x.v_I += ic.velocity_offset;
  x.q_IB = (x.q_IB * QuaternionFromEulerZyx(ic.attitude_offset.x(), ic.attitude_offset.y(), ic.attitude_offset.z())).normalized();
  x.w_B += ic.rate_offset;
  return x;
}

Scenario::Scenario(ScenarioConfig config, FlownReference reference, ControllerMaker controller)
    : config_(std::move(config)),
      sim_(BuildSimOptions(config_)),
      plant_(BuildPlant(config_)),
      model_(BuildControllerModel(BuildVehicle(config_.vehicle), config_.controller.model)),
      reference_(std::move(reference)),
      controller_(std::move(controller)) {
  if (!reference_.reference) throw std::invalid_argument("Scenario: no reference");
  if (!controller_) throw std::invalid_argument("Scenario: no controller design");
  initial_state_ = BuildInitialState(config_, plant_, *reference_.reference);
}

std::unique_ptr<Controller> Scenario::MakeController() const {
  std::unique_ptr<Controller> controller = controller_();
  if (!controller) throw std::invalid_argument("controller type '" + config_.controller.type + "': its factory made none");
  if (config_.controller.timeout) return WithStepTimeout(std::move(controller), *config_.controller.timeout);
  return controller;
}

}  // namespace mambosim