#pragma once
/// State estimation in the loop (docs/design.md §11): what the controller sees when it does not
/// see the true state. `simulink` follows the MathWorks minidrone flight software's estimator
/// structure: a complementary filter for roll and pitch (gyro-integrated Euler angles pulled
/// towards the accelerometer's gravity direction), yaw from the gyro (and the motion-capture yaw
/// if one is fused), and Kalman filtering of altitude (sonar, barometer + accelerometer) and
/// horizontal velocity (optical flow + accelerometer), the position integrated from the velocity
/// estimate. `mocap` is a lab set-up: attitude from the motion-capture pose (gyro-propagated
/// between its samples) and the same Kalman filter fed by the motion-capture position.

#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include <mambosim/model/vehicle.h>
#include <mambosim/schema/archive.h>
#include <mambosim/sense/sensors.h>
#include <mambosim/sense/truth.h>

namespace mambosim {

enum class EstimatorType { kTruth, kSimulink, kMocap };

struct EstimatorParams {
  EstimatorType type = EstimatorType::kTruth;
  // Complementary filter: each accelerometer sample pulls roll and pitch towards its gravity
  // direction by 1 − exp(−Δt/τ). The MathWorks estimator's weight 0.001 at 200 Hz is τ = 5 s.
  double attitude_time_constant = 5.0;  // s
  // The accelerometer corrects the attitude only while | |f_B|/g − 1 | is below this: it then
  // mostly sees gravity (MathWorks gyroAngleUpdateAccThreshold = 0.002). In a sustained
  // horizontal acceleration a, |f_B| = √(g² + a²) passes it for a < 0.063 g, and there the
  // accelerometer measures the thrust direction, pulling the tilt estimate towards level.
  double accelerometer_gate = 0.002;    // dimensionless
  // Yaw pulled towards a fused motion-capture yaw with this time constant (simulink type).
  double mocap_yaw_time_constant = 0.5;  // s
  // Extra white acceleration noise the Kalman filter allows beyond what it derives from the
  // sensors: the complementary filter's tilt error in accelerating flight (g · δθ; δθ ≈ 0.2°
  // gives 0.03 m/s², correlated over ~5 s), unmodelled biases.
  double process_noise_density = 0.1;    // (m/s²)/√Hz
  // Prior 1σ of the barometer bias (its start-up zeroing error).
  double baro_bias_sigma = 0.1;          // m
  // The floor the flight software measures altitude from (NED): it converts a sonar range into
  // z = ground_z − range·(e3·z_B) − e3·R r_sonar, whatever is really under the vehicle. None = the
  // plane the sensors see (termination.ground_z): the flight software knows the ground.
  std::optional<double> ground_z;        // m
  // Simulink's outlierBelowFloor (simulink type): an altitude estimate below the floor resets the
  // altitude filter to resting on it, z = ground_z − floor_reset_height, v_z = 0 (MathWorks
  // pInitialization.X0 = [−0.046, 0]). None = no reset.
  std::optional<double> floor_reset_height;  // m
  // Simulink's DeactivateAccelerationIfOFisnotusedduetolowaltitude (simulink type): below this
  // estimated height the horizontal velocity is not propagated with the accelerometer, so it holds
  // on the ground, where the optical flow is invalid (MathWorks: 0.4 m). None = always propagated.
  std::optional<double> min_height_for_acceleration;  // m
  // The MathWorks flight software's accelerometer prefilter (FIR_IMUaccel, 6 taps, unity DC gain,
  // linear phase: 2.5 samples = 12.5 ms of delay at 200 Hz) on every fresh accelerometer sample,
  // before the complementary filter and the Kalman filter. Off by default: it moves hardware_like.
  bool accelerometer_prefilter = false;
};

/// The scenario's `estimator` section, once: the type, the estimator's keys, then the sensor
/// suite's (VisitSensorSuiteParams). With type truth no other key applies.
void VisitEstimator(Archive& a, EstimatorParams& e, SensorSuiteParams& s);

/// Why `e` cannot run on `s` ("" if it can): a mocap estimator needs the motion-capture pose.
std::string EstimatorProblem(const EstimatorParams& e, const SensorSuiteParams& s);

/// FIR_IMUaccel's taps (Estimator.IMU.filterAccel.Coefficients of the MathWorks minidrone flight
/// software), newest sample first; symmetric, summing to 1.
inline constexpr std::array<double, 6> kSimulinkAccelFir = {0.0264077242, 0.140531361, 0.33306092,
                                                            0.33306092,   0.140531361, 0.0264077242};

/// Translational filter state: p_I (3), v_I (3), barometer bias (1).
using TranslationVector = Eigen::Matrix<double, 7, 1>;
using TranslationCovariance = Eigen::Matrix<double, 7, 7>;

class StateEstimator {
 public:
  StateEstimator(const EstimatorParams& params, const SensorSuiteParams& sensors, double ts, double gravity,
                 double ground_z);

  /// Start from a known state (the flight software's start-up state), with a small covariance.
  void Reset(const State& x0);

  /// One control period: propagate to t_k with the previous inertial readings, correct with the
  /// readings held at t_k. Returns the estimate the controller sees.
  const State& Update(const SensorReadings& r);

  const State& estimate() const { return x_; }
  const TranslationVector& translation() const { return t_; }
  const TranslationCovariance& covariance() const { return P_; }

 private:
  void PredictTranslation(const Vector3d& a_I);
  template <int M>
  void Correct(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, 7>& H,
               const Eigen::Matrix<double, M, M>& R);

  EstimatorParams p_;
  SensorSuiteParams s_;
  double ts_, gravity_, ground_z_;
  // Kalman filter noise, from the sensors' configuration (see the .cpp).
  double q_horizontal_ = 0.0, q_vertical_ = 0.0;  // (m/s²)²/Hz
  double r_sonar_ = 0.0, r_baro_ = 0.0, r_flow_ = 0.0, r_mocap_ = 0.0;

  Vector3d euler_ = Vector3d::Zero();  // roll, pitch, yaw (simulink)
  Quaterniond q_IB_ = Quaterniond::Identity();  // attitude (mocap)
  TranslationVector t_ = TranslationVector::Zero();
  TranslationCovariance P_ = TranslationCovariance::Zero();
  bool have_inertial_ = false;
  std::deque<Vector3d> accel_history_;  // the prefilter's last raw samples, newest first
  Vector3d filtered_accel_ = Vector3d::Zero();  // its output, m/s²
  Vector3d last_gyro_ = Vector3d::Zero(), last_accel_ = Vector3d::Zero();
  State x_;
};

/// The onboard path as an Estimator: the sensor suite sampled at each control instant and the
/// flight software's estimator (StateEstimator) run on its readings.
class OnboardEstimator final : public Estimator {
 public:
  /// `ground_z`: the plane the range sensor and the flow camera see (NED); the estimator measures
  /// altitude from params.ground_z, or from that plane when it is not set.
  OnboardEstimator(const EstimatorParams& params, const SensorSuiteParams& sensors, double ts, double gravity,
                   double ground_z);
  void Reset(const State& x0) override { estimator_.Reset(x0); }
  const State& Estimate(long k, const State& truth, PlantProbe& plant) override;
  const SensorReadings* readings() const override { return &readings_; }

 private:
  SensorSuite sensors_;
  StateEstimator estimator_;
  SensorReadings readings_;
};

/// The estimator `params` selects: the truth path (with `truth`'s delay and noise) for
/// EstimatorType::kTruth, the onboard path otherwise.
std::unique_ptr<Estimator> MakeEstimator(const EstimatorParams& params, const TruthPathParams& truth,
                                         const SensorSuiteParams& sensors, double ts, double gravity,
                                         double ground_z);

}  // namespace mambosim
