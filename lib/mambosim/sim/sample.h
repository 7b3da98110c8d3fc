#pragma once
/// One logged control instant of a run: what the engine hands to its outputs (the time series,
/// the metrics) as it flies.

#include <mambosim/control/controller.h>
#include <mambosim/math/so3.h>
#include <mambosim/model/vehicle.h>
#include <mambosim/sense/sensors.h>
#include <mambosim/trajectory/reference.h>

namespace mambosim {

/// One logged control instant: the plant state at t, what was asked, what was commanded.
struct Sample {
  double t = 0.0;                       // s
  State x;                              // true plant state at t
  FlatOutput ref;                       // reference at t
  Quaterniond q_ref = Quaterniond::Identity();  // reference attitude (flatness, heading mode)
  Wrench u;                             // wrench the controller commanded at t
  Vector4d motor_cmd = Vector4d::Zero();  // the allocator's motor commands for u, held over [t, t + Ts)
  bool saturated = false;               // Allocation::saturated: a motor command at or beyond its limit
  Vector3d wind_I = Vector3d::Zero();   // m/s, wind at t (set when a wind model is on)
  // With an estimator in the loop (estimator.type ≠ truth): what it estimated, from what it read.
  bool estimated = false;
  State x_est;                          // the state the controller saw
  SensorReadings sensors;               // the readings held at t
};

}  // namespace mambosim
