#pragma once
/// The engine's options (SimOptions) in their parts, each effect off by default: the clock, the
/// integration, the effects on the plant, the environment, what the controller sees and when a
/// run ends (docs/design.md §3, §11). A part's keys are declared beside its struct.

#include <optional>

#include <mambosim/control/flatness.h>
#include <mambosim/control/pid.h>
#include <mambosim/integrate/cvode_integrator.h>
#include <mambosim/model/aerodynamics.h>
#include <mambosim/model/ground.h>
#include <mambosim/model/wind.h>
#include <mambosim/schema/archive.h>
#include <mambosim/sense/estimator.h>
#include <mambosim/sense/sensors.h>
#include <mambosim/sense/truth.h>
#include <mambosim/sim/termination.h>

namespace mambosim {

/// External loads: constant force and torque, and linear body drag relative to a constant wind.
struct DisturbanceOptions {
  Vector3d force_I = Vector3d::Zero();    // N
  Vector3d torque_B = Vector3d::Zero();   // N·m
  Vector3d wind_I = Vector3d::Zero();     // m/s
  double drag_coefficient = 0.0;          // N/(m/s), f = −c (v_I − wind_I)
};

/// DisturbanceOptions' keys (the scenario's `disturbance` section), once.
void VisitDisturbanceOptions(Archive& a, DisturbanceOptions& d);

/// The actuators: motor commands reach the motors whole control periods late.
struct ActuatorOptions {
  int delay_steps = 0;  // control periods between a command and its zero-order hold on the motors
};

/// ActuatorOptions' keys (the scenario's `actuator` section), once.
void VisitActuatorOptions(Archive& a, ActuatorOptions& o);

/// Integrating the plant between control instants.
struct IntegrationOptions {
  CvodeOptions cvode;
  // |q| drift beyond which the quaternion is renormalised, which restarts CVODE (always
  // renormalised on kReinit). The plant uses q/|q|, so drift below it has no physical effect.
  double quaternion_tolerance = 1e-6;
};

/// Effects on the flown plant beyond the rigid body and its rotors.
struct PlantEffects {
  DisturbanceOptions disturbance;
  ActuatorOptions actuator;
  // Rotor drag, induced inflow, blade flapping and quadratic body drag; none = off.
  std::optional<AeroParams> aerodynamics;
};

/// What surrounds the vehicle, built from the scenario's `wind` and `ground` sections
/// (BuildSimOptions); empty in a configuration (ScenarioConfig::sim).
struct Environment {
  // Wind field (mean, gust, Dryden turbulence); none = only effects.disturbance.wind_I. It acts
  // through the air-relative velocity: the disturbance's drag_coefficient and the aerodynamics.
  std::optional<WindParams> wind;
  // Ground contact at termination.ground_z (which then no longer ends a run at first touch);
  // none = off.
  std::optional<GroundPlane> ground;
};

/// What the controller sees: the estimator `estimator.type` chooses (MakeEstimator) and the
/// options of its two paths.
struct SensingOptions {
  EstimatorParams estimator;  // truth: the controller sees the true state through `truth`
  TruthPathParams truth;      // the truth path's delay and noise (the `sensor` section); truth only
  SensorSuiteParams suite;    // the onboard sensors a non-truth estimator reads
};

/// How a run is flown: the clock and the parts above.
struct SimOptions {
  double ts = 0.005;          // s, control period (200 Hz)
  double duration = 10.0;     // s
  IntegrationOptions integration;
  PlantEffects effects;
  Environment environment;
  SensingOptions sensing;
  TerminationBounds termination;
  AttitudeMode reference_attitude = AttitudeMode::kHeading;  // for the logged q_ref
  // The gains of the inner loops that fly command levels above the wrench (control/inner_loops.h):
  // the Simulink FCS's (configs/controllers/pid.yaml); ts is the control period above.
  PidParams inner_loops;
};

}  // namespace mambosim
