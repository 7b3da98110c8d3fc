#pragma once
/// What the flight software receives from the Mambo's sensors at a control instant
/// (docs/design.md §11): the readings the onboard estimator consumes (sense/sensors.h makes them),
/// and what a controller that reads them itself — a whole flight code, estimator and controller —
/// is told of the sensors. Here, below both, so that the controller interface (control) and the
/// sensor suite (sense) share one definition.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mambosim {

using Eigen::Quaterniond;
using Eigen::Vector2d;
using Eigen::Vector3d;

/// What the flight software holds at a control instant: the latest (delayed) reading of every
/// sensor. `fresh` marks a reading that arrived at this instant; `valid` one the sensor reported
/// as good (a dropped echo, a camera too close to the ground, no reading yet: invalid).
struct SensorReadings {
  Vector3d gyro_B = Vector3d::Zero();      // rad/s
  bool gyro_valid = false, gyro_fresh = false;
  Vector3d accel_B = Vector3d::Zero();     // m/s², specific force
  bool accel_valid = false, accel_fresh = false;
  double sonar_range = 0.0;                // m
  bool sonar_valid = false, sonar_fresh = false;
  Vector2d flow_B = Vector2d::Zero();      // rad/s
  bool flow_valid = false, flow_fresh = false;
  double baro_altitude = 0.0;              // m
  bool baro_valid = false, baro_fresh = false;
  Vector3d mocap_p_I = Vector3d::Zero();   // m
  Quaterniond mocap_q_IB = Quaterniond::Identity();
  bool mocap_valid = false, mocap_fresh = false;
};

/// What a flight code that reads the raw sensors knows of them (the scenario's `estimator`
/// section): each sensor's sample rate (0: not fitted, never valid), where the range sensor and
/// the flow camera sit, and the floor the flight software measures altitude from.
struct SensorSuiteInfo {
  double gyro_rate = 0.0, accel_rate = 0.0, sonar_rate = 0.0, flow_rate = 0.0, baro_rate = 0.0;  // Hz
  double mocap_rate = 0.0;                       // Hz
  Vector3d sonar_position_B = Vector3d::Zero();  // m, in B
  Vector3d flow_position_B = Vector3d::Zero();   // m, in B
  double ground_z = 0.0;                         // m, the floor in I (NED)
};

}  // namespace mambosim
