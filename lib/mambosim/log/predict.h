#pragma once
/// Plant prediction and fitting against a flight log (docs/design.md §13.5): from the logged state
/// at a sample, mambosim's plant (model/vehicle.h) integrated under the logged motor commands for a
/// horizon, against what the log holds there; beside a constant-velocity predictor. And a fit of a
/// few physical parameters to those predictions (NLopt), with their uncertainty.

#include <string>
#include <vector>

#include <mambosim/log/flight_log.h>
#include <mambosim/model/vehicle.h>

namespace mambosim {

/// The parameters a fit may change, relative to the vehicle file.
struct PlantAdjustment {
  double thrust_scale = 1.0;         // × b (and so × k: the rotor's torque per ω² scales with it)
  double motor_time_constant = 0.0;  // s, τ_m
  double drag = 0.0;                 // kg/s, linear drag −c v on the body (still air)
  // A constant body torque: what balances the real vehicle's trim (a CoM off the rotors' centre,
  // unequal motors), which the logged hover commands show (rotor 4 runs ~15 % below the others).
  Vector3d torque_bias = Vector3d::Zero();  // N·m, in B
};

struct PredictionOptions {
  std::vector<double> horizons = {0.1, 0.25, 0.5};  // s
  int stride = 5;                    // samples between prediction starts
  // Starts from this time on; negative: from the end of the take-off phase plus 0.5 s.
  double from = -1.0;                // s
};

/// RMS errors at one horizon over every start.
struct PredictionError {
  double horizon = 0.0;             // s
  int starts = 0;
  double position = 0.0, velocity = 0.0, attitude = 0.0, vertical_velocity = 0.0;  // m, m/s, rad, m/s
};
struct PredictionResult {
  std::vector<PredictionError> plant, constant_velocity;
};

/// The vehicle with the adjustment applied.
VehicleParams Adjusted(const VehicleParams& v, const PlantAdjustment& a);

/// Predictions from the logged estimate (position, velocity, Euler angles, body rates) with the
/// logged motor commands, each held over its control period, by RK4 at the log's period; rotor
/// speeds start at the previous command's steady state.
PredictionResult PredictAgainstLog(const FlightLog& log, const VehicleParams& vehicle, const PlantAdjustment& a,
                                   const PredictionOptions& o = {});

/// A fitted parameter: the value, its 1σ (Gauss–Newton covariance of the residuals, with the
/// sample count reduced by their lag-1 autocorrelation), and the vehicle file's value.
struct FittedParameter {
  std::string name, unit;
  double value = 0.0, sigma = 0.0, shipped = 0.0;
};
struct PlantFit {
  std::vector<FittedParameter> parameters;  // thrust_scale, motor_time_constant, drag, torque_bias_x/y/z
  double equivalent_mass = 0.0;             // kg, m / thrust_scale (mass and b enter as b/m only)
  double equivalent_mass_sigma = 0.0;       // kg
  double rms_before = 0.0, rms_after = 0.0; // of the residuals (m/s)
  int residuals = 0, evaluations = 0;
  PredictionResult before, after;
};

/// The torque bias that cancels the mean rotor torque of the logged commands after the take-off
/// phase: the trim the vehicle flew with.
Vector3d TrimTorque(const FlightLog& log, const VehicleParams& vehicle);

/// Fits thrust_scale, motor_time_constant, drag and the torque bias (NLopt's BOBYQA, bounded,
/// from the shipped values and TrimTorque) to the velocity predictions at `fit_horizon` and the
/// body-rate predictions at a tenth of a second.
PlantFit FitPlant(const FlightLog& log, const VehicleParams& vehicle, const PredictionOptions& o = {}, double fit_horizon = 0.25);

}  // namespace mambosim
