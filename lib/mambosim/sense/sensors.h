#pragma once
/// The Mambo's onboard sensors (docs/design.md §11): gyro, accelerometer, downward ultrasonic range
/// sensor, downward optical flow, barometer, and an optional motion-capture pose. Each has its own
/// rate, white noise (a density), bias (constant + random walk), quantisation and range limits
/// where physical, and a delay; all noise is seeded. Readings are taken on the control grid: a
/// sensor of rate f samples at the first control instant at or after each of its ticks n/f.

#include <cstdint>
#include <deque>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <mambosim/math/random.h>
#include <mambosim/model/sensor_readings.h>
#include <mambosim/model/vehicle.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

/// In-flight vibration of an inertial sensor (docs/design.md §13.4): on each axis a narrow band of
/// noise, the sampled second-order resonance x_k = 2 r cos θ x_{k−1} − r² x_{k−2} + g n_k with
/// θ = 2π frequency/rate and r = exp(−π bandwidth/rate), g set so that its stationary 1σ is
/// `sigma`; scaled by (ω̄/reference_speed)², ω̄ the mean rotor speed (imbalance forces grow with ω²,
/// none with the rotors stopped). frequency is the band's centre as the sensor samples it: rotor
/// harmonics above the Nyquist frequency appear folded (aliased). Off while sigma is zero.
struct VibrationParams {
  Vector3d sigma = Vector3d::Zero();  // unit, 1σ per axis at reference_speed
  double frequency = 0.0;             // Hz, centre of the sampled band, in (0, rate/2)
  double bandwidth = 1.0;             // Hz, the resonance's width (r = exp(−π bandwidth/rate))
  double reference_speed = 1.0;       // rad/s, the mean rotor speed at which sigma holds
  bool enabled() const { return !sigma.isZero(); }
};

/// VibrationParams' keys: name, bounds, unit and doc line, once (schema/archive.h).
void VisitVibrationParams(Archive& a, VibrationParams& v);

/// A 3-axis inertial sensor (gyro in rad/s, accelerometer in m/s²).
struct InertialSensorParams {
  double rate = 200.0;                  // Hz
  double noise_density = 0.0;           // unit/√Hz; 1σ per sample = noise_density·√rate
  Vector3d bias = Vector3d::Zero();     // unit, constant (the residual after start-up calibration)
  double bias_random_walk = 0.0;        // unit/√s; per sample the bias moves by N(0, rw²/rate)
  double range = std::numeric_limits<double>::infinity();  // unit, each axis saturates at ±range
  double resolution = 0.0;              // unit, quantisation step; 0 = none
  int delay_steps = 0;                  // control periods
  VibrationParams vibration;            // in flight, on top of the white noise
};

/// InertialSensorParams' keys, once (units "unit": rad/s for the gyro, m/s² for the accelerometer).
void VisitInertialSensorParams(Archive& a, InertialSensorParams& p);

/// Why `p` cannot be sampled ("" if it can): a vibration band at or above the Nyquist frequency.
std::string InertialSensorProblem(const InertialSensorParams& p);

/// The flight software's start-up calibration (docs/design.md §13.3): at rest on the floor, before
/// take-off, it averages `samples` readings of each inertial sensor and takes the mean (the
/// accelerometer's less the level reading (0, 0, −g)) as its bias. With it on, the configured
/// `bias` is the sensor's true turn-on bias, which the calibration removes, and what is left is what
/// the calibration leaves: the mean of its own white noise (1σ = N √rate/√samples), the floor's tilt
/// (the accelerometer reads R_floorᵀ (0, 0, −g), taken for a level reading), and the bias random
/// walk from then on.
struct StartupCalibration {
  bool enabled = false;
  int samples = 400;                    // readings averaged (the Rolling Spider: calibCycles = 400, 2 s)
  Vector2d floor_tilt = Vector2d::Zero();  // rad, the floor's roll and pitch under the vehicle
};

/// StartupCalibration's keys, once.
void VisitStartupCalibration(Archive& a, StartupCalibration& c);

/// Downward ultrasonic range sensor: the distance to the ground along z_B (down through the tilt).
struct RangeSensorParams {
  bool enabled = true;
  double rate = 200.0;                  // Hz
  double noise_density = 0.0;           // m/√Hz
  double min_range = 0.0;               // m, closer is invalid
  double max_range = std::numeric_limits<double>::infinity();  // m, farther is invalid
  double max_tilt = M_PI / 2;           // rad, beyond it the echo is lost (invalid)
  double dropout_probability = 0.0;     // per sample
  double resolution = 0.0;              // m
  int delay_steps = 0;
  // Mount point in B (FRD: +z below the CoM): the range is measured from there. Zero = the CoM.
  Vector3d position_B = Vector3d::Zero();  // m
};

/// RangeSensorParams' keys, once.
void VisitRangeSensorParams(Archive& a, RangeSensorParams& p);

/// Why `p` measures nothing ("" if it does): min_range must be below max_range.
std::string RangeSensorProblem(const RangeSensorParams& p);

/// Downward optical flow: the angular rate (rad/s, in B) of the line of sight to the ground
/// point under the camera, ω = −(e3 × v_B)/d − (w_B − (w_B·e3) e3) with d the distance along z_B.
struct FlowSensorParams {
  bool enabled = true;
  double rate = 60.0;                   // Hz
  double noise_density = 0.0;           // (rad/s)/√Hz
  double min_height = 0.0;              // m, below it the image is out of focus (invalid)
  double max_flow = std::numeric_limits<double>::infinity();  // rad/s per axis, beyond: invalid
  int delay_steps = 0;
  // Camera position in B: it sees the ground from there, moving at v_B + w_B × position_B.
  Vector3d position_B = Vector3d::Zero();  // m
};

/// FlowSensorParams' keys, once.
void VisitFlowSensorParams(Archive& a, FlowSensorParams& p);

/// Barometric altitude above the start-up level (the flight software zeroes it on the ground).
struct BarometerParams {
  bool enabled = true;
  double rate = 200.0;                  // Hz
  double noise_density = 0.0;           // m/√Hz
  double bias = 0.0;                    // m
  double bias_random_walk = 0.0;        // m/√s
  double resolution = 0.0;              // m
  int delay_steps = 0;
};

/// BarometerParams' keys, once.
void VisitBarometerParams(Archive& a, BarometerParams& p);

/// Motion-capture pose (position in I, attitude q_IB), as in lab flights.
struct MocapParams {
  bool enabled = false;
  double rate = 100.0;                  // Hz
  double position_noise_density = 0.0;  // m/√Hz
  double attitude_noise_density = 0.0;  // rad/√Hz, a body-frame rotation vector
  int delay_steps = 0;
};

/// MocapParams' keys, once.
void VisitMocapParams(Archive& a, MocapParams& p);

/// The onboard sensors a non-truth estimator reads (the scenario's `estimator` section, below its
/// own keys), each with its own noise stream from `seed`.
struct SensorSuiteParams {
  InertialSensorParams gyro;
  InertialSensorParams accelerometer;
  RangeSensorParams sonar;
  FlowSensorParams optical_flow;
  BarometerParams barometer;
  MocapParams mocap;
  StartupCalibration calibration;
  std::uint64_t seed = 1;
};

/// SensorSuiteParams' keys, once: seed, calibration, then one section per sensor.
void VisitSensorSuiteParams(Archive& a, SensorSuiteParams& s);

/// Each sensor's section name and rate (Hz), in the suite's order: every one is sampled on the
/// control grid, so none may be faster than the control rate.
std::vector<std::pair<const char*, double>> SensorRates(const SensorSuiteParams& s);

/// What a flight code reading these sensors is told of them (SensorSuiteInfo): the rates of the
/// fitted sensors (0 for one switched off), their mounts, and `ground_z`, the floor the flight
/// software measures altitude from.
SensorSuiteInfo DescribeSensors(const SensorSuiteParams& params, double ground_z);

/// Specific force in B, f_B = R_IBᵀ (a_I − g e3): (0, 0, −g) level at rest, 0 in free fall.
Vector3d SpecificForce(const Quaterniond& q_IB, const Vector3d& a_I, double gravity);

/// Line-of-sight rate of the ground point under a downward camera at distance d along z_B.
Vector2d OpticalFlow(const Vector3d& v_B, const Vector3d& w_B, double distance);

/// The whole sensor suite, sampled once per control period.
class SensorSuite {
 public:
  /// `ground_z`: the ground plane (NED) the range sensor and the flow camera see.
  SensorSuite(const SensorSuiteParams& params, double ts, double gravity, double ground_z);

  /// Sample at control step k (t_k = k·ts) from the true state and its acceleration a_I (from
  /// the plant derivative at t_k); returns the readings the flight software holds at t_k.
  SensorReadings Sample(long k, const State& x, const Vector3d& a_I);

  /// The current biases (for tests and logs).
  const Vector3d& gyro_bias() const { return gyro_.bias; }
  const Vector3d& accel_bias() const { return accel_.bias; }
  double baro_bias() const { return baro_bias_; }

 private:
  // One sensor's tick schedule and delay line of (control step, reading, valid).
  template <class T>
  struct Channel {
    double rate = 0.0;
    int delay_steps = 0;
    long next_tick = 0;  // index n of the next tick at n/rate
    struct Entry {
      long step;
      T value;
      bool valid;
    };
    std::deque<Entry> line;
    bool Due(double t) const;
    void Push(long k, const T& value, bool valid);
    // The reading held at step k; returns false if none has arrived yet.
    bool Output(long k, T& value, bool& valid, bool& fresh);
  };
  struct InertialState {
    Vector3d bias = Vector3d::Zero();
    NormalRandom rng;
    // Vibration: its own stream (switching it on leaves the white noise unchanged), the two
    // previous resonator outputs per axis, and the driving gain and coefficients.
    NormalRandom vibration_rng;
    Vector3d vib_1 = Vector3d::Zero(), vib_2 = Vector3d::Zero();
    Vector3d vib_gain = Vector3d::Zero();
    double a1 = 0.0, a2 = 0.0;
    InertialState(std::uint64_t seed, std::uint64_t vibration_seed) : rng(seed), vibration_rng(vibration_seed) {}
  };
  static void SetUpVibration(const InertialSensorParams& p, InertialState& s);
  Vector3d MeasureInertial(const InertialSensorParams& p, InertialState& s, const Vector3d& truth, double rotor_speed);

  SensorSuiteParams p_;
  double ts_, gravity_, ground_z_;
  InertialState gyro_, accel_;
  NormalRandom sonar_rng_, flow_rng_, baro_rng_, mocap_rng_;
  double baro_bias_ = 0.0;
  Channel<Vector3d> gyro_ch_, accel_ch_;
  Channel<double> sonar_ch_, baro_ch_;
  Channel<Vector2d> flow_ch_;
  struct Pose {
    Vector3d p_I;
    Quaterniond q_IB;
  };
  Channel<Pose> mocap_ch_;
};

}  // namespace mambosim
