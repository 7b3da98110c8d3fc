#include <mambosim/sense/estimator.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <mambosim/math/so3.h>

namespace mambosim {

namespace {

// Smallest measurement variance the filter uses, so that noise-free sensors (a test set-up) keep
// the innovation covariance invertible: 0.1 mm, far below any physical sensor's noise.
constexpr double kMinMeasurementVariance = 1e-8;  // m², (m/s)²

double Sq(double v) { return v * v; }

// 1σ per sample of white noise of density N sampled at f: N √f.
double SampleVariance(double density, double rate) { return std::max(Sq(density) * rate, kMinMeasurementVariance); }

}  // namespace

void VisitEstimator(Archive& a, EstimatorParams& e, SensorSuiteParams& s) {
  a.Enum("type", e.type,
         std::vector<std::pair<const char*, EstimatorType>>{
             {"truth", EstimatorType::kTruth}, {"simulink", EstimatorType::kSimulink}, {"mocap", EstimatorType::kMocap}},
         false,
         {"", "truth: the controller sees the true state (through sensor:); simulink: the Simulink flight software's "
              "estimator on the sensors below; mocap: motion capture. The keys below need simulink or mocap"});
  if (!a.Applies(e.type != EstimatorType::kTruth,
                 "has no effect with estimator.type: truth (the controller sees the true state, through the sensor: "
                 "section)"))
    return;
  a.Number("attitude_time_constant", e.attitude_time_constant, kPositive, false,
           {"s", "complementary filter: roll and pitch pulled towards the accelerometer's gravity direction"});
  a.Number("accelerometer_gate", e.accelerometer_gate, kPositive, false,
           {"", "the accelerometer corrects the attitude only while | |f_B|/g − 1 | is below it"});
  a.Number("mocap_yaw_time_constant", e.mocap_yaw_time_constant, kPositive, false,
           {"s", "yaw pulled towards a fused motion-capture yaw (simulink)"});
  a.Number("process_noise_density", e.process_noise_density, kNonNegative, false,
           {"(m/s²)/√Hz", "extra white acceleration noise the Kalman filter allows"});
  a.Number("baro_bias_sigma", e.baro_bias_sigma, kPositive, false, {"m", "prior 1σ of the barometer bias"});
  a.OptionalNumber("ground_z", e.ground_z, kAnyNumber,
                   {"m", "the floor the flight software measures altitude from; ~ = termination.ground_z", kOmitDefault});
  a.OptionalNumber("floor_reset_height", e.floor_reset_height, kNonNegative,
                   {"m", "an altitude estimate below the floor resets to resting this high (simulink); ~ = no reset",
                    kOmitDefault});
  a.OptionalNumber("min_height_for_acceleration", e.min_height_for_acceleration, kNonNegative,
                   {"m", "below it the horizontal velocity is not propagated with the accelerometer (simulink); "
                         "~ = always",
                    kOmitDefault});
  a.Bool("accelerometer_prefilter", e.accelerometer_prefilter, false,
         {"", "the flight software's 6-tap FIR on every accelerometer sample", kOmitDefault});
  VisitSensorSuiteParams(a, s);
}

std::string EstimatorProblem(const EstimatorParams& e, const SensorSuiteParams& s) {
  if (e.type == EstimatorType::kMocap && !s.mocap.enabled)
    return "estimator.type: mocap needs the motion-capture pose (estimator.mocap.enabled: true)";
  return "";
}

StateEstimator::StateEstimator(const EstimatorParams& params, const SensorSuiteParams& sensors, double ts,
                               double gravity, double ground_z)
    : p_(params), s_(sensors), ts_(ts), gravity_(gravity), ground_z_(ground_z) {
  // Process noise of the position/velocity filter, driven by the measured acceleration: the
  // accelerometer's white noise N_f, plus the attitude error's share g·δθ in the horizontal:
  // - complementary filter: each sample moves the tilt by k = Δt/τ towards the accelerometer's
  //   angle, whose noise is σ_f/g; the tilt error is then low-pass noise of variance
  //   (k/2)(σ_f/g)² and correlation time τ, whose spectral density at low frequency is
  //   2 τ (k/2) σ_f²/g² = N_f²/g²: its acceleration error has the accelerometer's own density.
  // - motion capture: the attitude noise density N_θ gives g N_θ.
  const double n_f2 = Sq(s_.accelerometer.noise_density);
  const double attitude_share = p_.type == EstimatorType::kMocap && s_.mocap.enabled
                                    ? Sq(gravity_ * s_.mocap.attitude_noise_density)
                                    : n_f2;
  q_vertical_ = n_f2 + Sq(p_.process_noise_density);
  q_horizontal_ = n_f2 + attitude_share + Sq(p_.process_noise_density);
  r_sonar_ = SampleVariance(s_.sonar.noise_density, s_.sonar.rate);
  r_baro_ = SampleVariance(s_.barometer.noise_density, s_.barometer.rate);
  r_flow_ = std::max(Sq(s_.optical_flow.noise_density) * s_.optical_flow.rate, 1e-12);  // (rad/s)²
  r_mocap_ = SampleVariance(s_.mocap.position_noise_density, s_.mocap.rate);
}

void StateEstimator::Reset(const State& x0) {
  euler_ = EulerZyxFromQuaternion(x0.q_IB);
  q_IB_ = x0.q_IB;
  t_.setZero();
  t_.segment<3>(0) = x0.p_I;
  t_.segment<3>(3) = x0.v_I;
  P_.setZero();
  // Start-up uncertainty: 1 cm, 1 cm/s (a known start), and the barometer's zeroing prior.
  P_.diagonal().segment<3>(0).setConstant(Sq(0.01));
  P_.diagonal().segment<3>(3).setConstant(Sq(0.01));
  P_(6, 6) = Sq(p_.baro_bias_sigma);
  have_inertial_ = false;
  accel_history_.clear();
  x_ = x0;
}

void StateEstimator::PredictTranslation(const Vector3d& a_I) {
  // Constant acceleration over Ts: p += v Ts + a Ts²/2, v += a Ts; the bias is a random walk.
  const double ts = ts_;
  t_.segment<3>(0) += ts * t_.segment<3>(3) + 0.5 * ts * ts * a_I;
  t_.segment<3>(3) += ts * a_I;
  TranslationCovariance F = TranslationCovariance::Identity();
  F.block<3, 3>(0, 3) = ts * Matrix3d::Identity();
  // White acceleration of density q: Q = q [[Ts³/3, Ts²/2], [Ts²/2, Ts]] per axis.
  TranslationCovariance Q = TranslationCovariance::Zero();
  for (int i = 0; i < 3; ++i) {
    const double q = i < 2 ? q_horizontal_ : q_vertical_;
    Q(i, i) = q * ts * ts * ts / 3.0;
    Q(i, i + 3) = Q(i + 3, i) = q * ts * ts / 2.0;
    Q(i + 3, i + 3) = q * ts;
  }
  Q(6, 6) = Sq(s_.barometer.bias_random_walk) * ts;
  P_ = F * P_ * F.transpose() + Q;
}

template <int M>
void StateEstimator::Correct(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, 7>& H,
                             const Eigen::Matrix<double, M, M>& R) {
  const Eigen::Matrix<double, M, M> S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, 7, M> K = P_ * H.transpose() * S.inverse();
  t_ += K * innovation;
  // Joseph form: stays symmetric positive definite under round-off.
  const TranslationCovariance I_KH = TranslationCovariance::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
}

const State& StateEstimator::Update(const SensorReadings& r_in) {
  const bool simulink = p_.type == EstimatorType::kSimulink;
  // The accelerometer prefilter (FIR over the fresh samples; between them the last output holds).
  const SensorReadings* r_used = &r_in;
  SensorReadings filtered;
  if (p_.accelerometer_prefilter && r_in.accel_valid) {
    if (r_in.accel_fresh || accel_history_.empty()) {
      // The first sample fills the history, as if the vehicle had read it for ever: a run starts
      // in flight, where a zero history would read 25 ms of free fall.
      if (accel_history_.empty()) accel_history_.assign(kSimulinkAccelFir.size(), r_in.accel_B);
      accel_history_.pop_back();
      accel_history_.push_front(r_in.accel_B);
      filtered_accel_.setZero();
      for (std::size_t i = 0; i < kSimulinkAccelFir.size(); ++i) filtered_accel_ += kSimulinkAccelFir[i] * accel_history_[i];
    }
    filtered = r_in;
    filtered.accel_B = filtered_accel_;
    r_used = &filtered;
  }
  const SensorReadings& r = *r_used;
  // 1. Propagate over [t_{k−1}, t_k] with the inertial readings held then (zero-order hold).
  if (have_inertial_) {
    const Quaterniond q_prev = simulink ? QuaternionFromEulerZyx(euler_.x(), euler_.y(), euler_.z()) : q_IB_;
    if (simulink) {
      // ZYX Euler-angle rates from body rates.
      const double sr = std::sin(euler_.x()), cr = std::cos(euler_.x());
      const double tp = std::tan(euler_.y()), cp = std::cos(euler_.y());
      const Vector3d& w = last_gyro_;
      euler_ += ts_ * Vector3d(w.x() + sr * tp * w.y() + cr * tp * w.z(), cr * w.y() - sr * w.z(),
                               (sr * w.y() + cr * w.z()) / cp);
    } else {
      q_IB_ = (q_IB_ * Exp(ts_ * last_gyro_)).normalized();
    }
    // Acceleration in I from the specific force: a_I = R_IB f_B + g e3.
    Vector3d a_I = q_prev * last_accel_ + gravity_ * Vector3d::UnitZ();
    const bool hold_horizontal =
        simulink && p_.min_height_for_acceleration && ground_z_ - t_(2) < *p_.min_height_for_acceleration;
    const TranslationCovariance P_before = P_;
    if (hold_horizontal) a_I.head<2>().setZero();
    PredictTranslation(a_I);
    if (hold_horizontal) {
      // Near the ground the horizontal velocity is held, and so is its covariance: the flight
      // software's fixed-gain filter does not grow its confidence interval either, and a grown
      // position–velocity covariance would make the first flow reading jump the position.
      for (const int i : {0, 1, 3, 4}) {
        P_.row(i) = P_before.row(i);
        P_.col(i) = P_before.col(i);
      }
    }
    if (simulink && p_.floor_reset_height && t_(2) > ground_z_) {
      // Below the floor: back to resting on it, as known as at start-up.
      t_(2) = ground_z_ - *p_.floor_reset_height;
      t_(5) = 0.0;
      for (const int i : {2, 5}) {
        P_.row(i).setZero();
        P_.col(i).setZero();
        P_(i, i) = Sq(0.01);
      }
    }
  }

  // 2. Attitude corrections.
  if (simulink) {
    if (r.accel_valid && r.accel_fresh && std::abs(r.accel_B.norm() / gravity_ - 1.0) < p_.accelerometer_gate) {
      // Level: f_B = g (sin θ, −sin φ cos θ, −cos φ cos θ).
      const Vector3d& f = r.accel_B;
      const double roll_acc = std::atan2(-f.y(), -f.z());
      const double pitch_acc = std::atan2(f.x(), std::hypot(f.y(), f.z()));
      const double k = 1.0 - std::exp(-1.0 / (s_.accelerometer.rate * p_.attitude_time_constant));
      euler_.x() += k * WrapAngle(roll_acc - euler_.x());
      euler_.y() += k * (pitch_acc - euler_.y());
    }
    if (s_.mocap.enabled && r.mocap_valid && r.mocap_fresh) {
      const double k = 1.0 - std::exp(-1.0 / (s_.mocap.rate * p_.mocap_yaw_time_constant));
      euler_.z() += k * WrapAngle(EulerZyxFromQuaternion(r.mocap_q_IB).z() - euler_.z());
    }
    euler_.x() = WrapAngle(euler_.x());
    euler_.z() = WrapAngle(euler_.z());
  } else if (r.mocap_valid && r.mocap_fresh) {
    q_IB_ = r.mocap_q_IB;
  }
  const Quaterniond q_now = simulink ? QuaternionFromEulerZyx(euler_.x(), euler_.y(), euler_.z()) : q_IB_;
  const Matrix3d R_IB = q_now.toRotationMatrix();

  // 3. Translational corrections, each from a reading that arrived at this instant.
  if (simulink && r.sonar_valid && r.sonar_fresh) {
    // Range through the tilt: z = ground_z − range · (e3·z_B).
    Eigen::Matrix<double, 1, 7> H = Eigen::Matrix<double, 1, 7>::Zero();
    H(0, 2) = 1.0;
    const Vector3d& r_sonar = s_.sonar.position_B;
    const double z_meas = r_sonar.isZero() ? ground_z_ - r.sonar_range * R_IB(2, 2)
                                           : ground_z_ - r.sonar_range * R_IB(2, 2) - (R_IB * r_sonar).z();
    Correct<1>(Eigen::Matrix<double, 1, 1>(z_meas - t_(2)), H, Eigen::Matrix<double, 1, 1>(r_sonar_));
  }
  if (simulink && r.baro_valid && r.baro_fresh) {
    // Altitude above the start-up level plus the bias: h_baro = −z + b.
    Eigen::Matrix<double, 1, 7> H = Eigen::Matrix<double, 1, 7>::Zero();
    H(0, 2) = -1.0;
    H(0, 6) = 1.0;
    Correct<1>(Eigen::Matrix<double, 1, 1>(r.baro_altitude - (-t_(2) + t_(6))), H,
               Eigen::Matrix<double, 1, 1>(r_baro_));
  }
  if (simulink && r.flow_valid && r.flow_fresh && r.gyro_valid && R_IB(2, 2) > 0.0) {
    // De-rotate the flow with the gyro and scale it by the estimated distance along z_B:
    // v_B,x = −(ω_y + w_y) d, v_B,y = (ω_x + w_x) d. Its error grows with the height error.
    // A camera mounted at r_B sees the ground from its own height, moving at v_B + w_B × r_B.
    const Vector3d& r_cam = s_.optical_flow.position_B;
    const double h_cam = r_cam.isZero() ? ground_z_ - t_(2) : ground_z_ - t_(2) - (R_IB * r_cam).z();
    const double d = std::max(h_cam, 0.0) / R_IB(2, 2);
    Vector2d v_B_meas(-(r.flow_B.y() + r.gyro_B.y()) * d, (r.flow_B.x() + r.gyro_B.x()) * d);
    if (!r_cam.isZero()) v_B_meas -= r.gyro_B.cross(r_cam).head<2>();
    Eigen::Matrix<double, 2, 7> H = Eigen::Matrix<double, 2, 7>::Zero();
    H.block<2, 3>(0, 3) = R_IB.transpose().topRows<2>();  // v_B,xy = (R_IBᵀ v_I)_xy
    const Vector2d innovation = v_B_meas - H.block<2, 3>(0, 3) * t_.segment<3>(3);
    // The flow corrects the horizontal velocity only, as in the flight software, whose velocity
    // filter (optical flow + accelerometer) is separate from its altitude filter: v_z enters the
    // prediction as the altitude filter's estimate, not as a state the flow may move. Letting it
    // move v_z through the tilt (R_IBᵀ's z column) turns a large flow innovation after a sonar
    // outage, when v_z's variance has grown, into metres per second of climb or sink.
    H.col(5).setZero();
    const double r_v = std::max(r_flow_ * d * d, kMinMeasurementVariance);
    Correct<2>(innovation, H, r_v * Eigen::Matrix2d::Identity());
  }
  if (s_.mocap.enabled && r.mocap_valid && r.mocap_fresh) {
    Eigen::Matrix<double, 3, 7> H = Eigen::Matrix<double, 3, 7>::Zero();
    H.block<3, 3>(0, 0).setIdentity();
    Correct<3>(r.mocap_p_I - t_.segment<3>(0), H, r_mocap_ * Matrix3d::Identity());
  }

  if (r.gyro_valid && r.accel_valid) {
    last_gyro_ = r.gyro_B;
    last_accel_ = r.accel_B;
    have_inertial_ = true;
  }
  x_.p_I = t_.segment<3>(0);
  x_.v_I = t_.segment<3>(3);
  x_.q_IB = q_now;
  if (r.gyro_valid) x_.w_B = r.gyro_B;
  return x_;
}

OnboardEstimator::OnboardEstimator(const EstimatorParams& params, const SensorSuiteParams& sensors, double ts,
                                   double gravity, double ground_z)
    : sensors_(sensors, ts, gravity, ground_z), estimator_(params, sensors, ts, gravity, params.ground_z.value_or(ground_z)) {}

const State& OnboardEstimator::Estimate(long k, const State& truth, PlantProbe& plant) {
  readings_ = sensors_.Sample(k, truth, plant.AccelerationAt(k));
  return estimator_.Update(readings_);
}

std::unique_ptr<Estimator> MakeEstimator(const EstimatorParams& params, const TruthPathParams& truth,
                                         const SensorSuiteParams& sensors, double ts, double gravity, double ground_z) {
  if (params.type == EstimatorType::kTruth) return std::make_unique<TruthEstimator>(truth);
  return std::make_unique<OnboardEstimator>(params, sensors, ts, gravity, ground_z);
}

}  // namespace mambosim
