#include <mambosim/sense/sensors.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <mambosim/math/so3.h>

namespace mambosim {

namespace {

// Independent noise streams per sensor, so switching one sensor on or off leaves the others'
// noise unchanged: the suite seed mixed with the sensor's index (SplitMix64's finaliser).
std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Quantise(double v, double resolution) {
  return resolution > 0.0 ? resolution * std::round(v / resolution) : v;
}

// Tolerance of the tick schedule on the control grid: t_k = k·Ts is exact to round-off.
constexpr double kTickTolerance = 1e-9;  // s

}  // namespace

void VisitVibrationParams(Archive& a, VibrationParams& v) {
  a.Vec3("sigma", v.sigma, kNonNegative, true, {"unit", "1σ per axis at reference_speed"});
  a.Number("frequency", v.frequency, kPositive, true, {"Hz", "centre of the sampled band (below rate/2)"});
  a.Number("bandwidth", v.bandwidth, kPositive, true, {"Hz", "the resonance's width"});
  a.Number("reference_speed", v.reference_speed, kPositive, true, {"rad/s", "mean rotor speed at which sigma holds"});
}

void VisitInertialSensorParams(Archive& a, InertialSensorParams& p) {
  a.Number("rate", p.rate, kPositive, false, {"Hz", "sample rate (at most the control rate)"});
  a.Number("noise_density", p.noise_density, kNonNegative, false,
           {"unit/√Hz", "white noise; 1σ per sample = density·√rate"});
  a.Vec3("bias", p.bias, kAnyNumber, false, {"unit", "constant bias (the residual after start-up calibration)"});
  a.Number("bias_random_walk", p.bias_random_walk, kNonNegative, false, {"unit/√s", "bias random walk"});
  a.NumberOrInfinity("range", p.range, kPositive, {"unit", "each axis saturates at ±range; ~ = none"});
  a.Number("resolution", p.resolution, kNonNegative, false, {"unit", "quantisation step; 0 = none"});
  a.Integer("delay_steps", p.delay_steps, 0, 1000, false, {"", "control periods of delay"});
  a.Section("vibration", [&](Archive& s) { VisitVibrationParams(s, p.vibration); }, false,
            {"", "in-flight vibration, a resonance scaled by the rotor speed (docs/design.md §13.4); absent = none",
             kOmitDefault});
}

std::string InertialSensorProblem(const InertialSensorParams& p) {
  if (!p.vibration.enabled() || p.vibration.frequency < 0.5 * p.rate) return "";
  return fmt::format("vibration.frequency {} Hz is not below the sensor's Nyquist frequency {} Hz (give the band as "
                     "sampled, folded)",
                     p.vibration.frequency, 0.5 * p.rate);
}

void VisitStartupCalibration(Archive& a, StartupCalibration& c) {
  a.Bool("enabled", c.enabled, false, {"", "average the sensors at rest before flight"});
  a.Integer("samples", c.samples, 1, 1000000, false, {"", "readings averaged"});
  a.Angle("floor_roll_deg", c.floor_tilt.x(), Range(-45.0, 45.0), false, {"deg", "roll of the floor it rests on"});
  a.Angle("floor_pitch_deg", c.floor_tilt.y(), Range(-45.0, 45.0), false, {"deg", "pitch of the floor it rests on"});
}

void VisitRangeSensorParams(Archive& a, RangeSensorParams& p) {
  a.Bool("enabled", p.enabled, false, {"", "the downward range sensor"});
  a.Number("rate", p.rate, kPositive, false, {"Hz", "sample rate"});
  a.Number("noise_density", p.noise_density, kNonNegative, false, {"m/√Hz", "white noise"});
  a.Number("min_range", p.min_range, kNonNegative, false, {"m", "closer is invalid"});
  a.NumberOrInfinity("max_range", p.max_range, kPositive, {"m", "farther is invalid; ~ = none"});
  a.Angle("max_tilt_deg", p.max_tilt, Bounds{0.0, 90.0, true, false}, false, {"deg", "beyond it the echo is lost"});
  a.Number("dropout_probability", p.dropout_probability, Range(0.0, 1.0), false, {"", "per sample"});
  a.Number("resolution", p.resolution, kNonNegative, false, {"m", "quantisation step; 0 = none"});
  a.Integer("delay_steps", p.delay_steps, 0, 1000, false, {"", "control periods of delay"});
  a.Vec3("position", p.position_B, kAnyNumber, false, {"m", "mounting point in B", kOmitDefault});
}

std::string RangeSensorProblem(const RangeSensorParams& p) {
  if (p.min_range < p.max_range) return "";
  return fmt::format("min_range ({} m) must be below max_range ({} m)", p.min_range, p.max_range);
}

void VisitFlowSensorParams(Archive& a, FlowSensorParams& p) {
  a.Bool("enabled", p.enabled, false, {"", "the downward camera's optical flow"});
  a.Number("rate", p.rate, kPositive, false, {"Hz", "sample rate"});
  a.Number("noise_density", p.noise_density, kNonNegative, false, {"(rad/s)/√Hz", "white noise"});
  a.Number("min_height", p.min_height, kNonNegative, false, {"m", "below it the image is out of focus (invalid)"});
  a.NumberOrInfinity("max_flow", p.max_flow, kPositive, {"rad/s", "per axis, beyond it invalid; ~ = none"});
  a.Integer("delay_steps", p.delay_steps, 0, 1000, false, {"", "control periods of delay"});
  a.Vec3("position", p.position_B, kAnyNumber, false, {"m", "mounting point in B", kOmitDefault});
}

void VisitBarometerParams(Archive& a, BarometerParams& p) {
  a.Bool("enabled", p.enabled, false, {"", "the barometric altimeter"});
  a.Number("rate", p.rate, kPositive, false, {"Hz", "sample rate"});
  a.Number("noise_density", p.noise_density, kNonNegative, false, {"m/√Hz", "white noise"});
  a.Number("bias", p.bias, kAnyNumber, false, {"m", "constant bias"});
  a.Number("bias_random_walk", p.bias_random_walk, kNonNegative, false, {"m/√s", "bias random walk"});
  a.Number("resolution", p.resolution, kNonNegative, false, {"m", "quantisation step; 0 = none"});
  a.Integer("delay_steps", p.delay_steps, 0, 1000, false, {"", "control periods of delay"});
}

void VisitMocapParams(Archive& a, MocapParams& p) {
  a.Bool("enabled", p.enabled, false, {"", "a motion-capture pose"});
  a.Number("rate", p.rate, kPositive, false, {"Hz", "sample rate"});
  a.Number("position_noise_density", p.position_noise_density, kNonNegative, false,
           {"m/√Hz", "white noise on the position"});
  a.Number("attitude_noise_density", p.attitude_noise_density, kNonNegative, false,
           {"rad/√Hz", "white noise on the attitude (a body-frame rotation vector)"});
  a.Integer("delay_steps", p.delay_steps, 0, 1000, false, {"", "control periods of delay"});
}

void VisitSensorSuiteParams(Archive& a, SensorSuiteParams& s) {
  a.UInt64("seed", s.seed, false, {"", "seed of the sensors' noise"});
  a.Section("calibration", [&](Archive& g) { VisitStartupCalibration(g, s.calibration); }, false,
            {"", "the start-up calibration (docs/design.md §13.3)", kOmitDefault});
  a.Section("gyro", [&](Archive& g) { VisitInertialSensorParams(g, s.gyro); }, false, {"", "the gyroscope (unit: rad/s)"});
  a.Section("accelerometer", [&](Archive& g) { VisitInertialSensorParams(g, s.accelerometer); }, false,
            {"", "the accelerometer (unit: m/s²)"});
  a.Section("sonar", [&](Archive& g) { VisitRangeSensorParams(g, s.sonar); }, false, {"", "the sonar"});
  a.Section("optical_flow", [&](Archive& g) { VisitFlowSensorParams(g, s.optical_flow); }, false,
            {"", "the optical flow"});
  a.Section("barometer", [&](Archive& g) { VisitBarometerParams(g, s.barometer); }, false, {"", "the barometer"});
  a.Section("mocap", [&](Archive& g) { VisitMocapParams(g, s.mocap); }, false, {"", "motion capture"});
}

std::vector<std::pair<const char*, double>> SensorRates(const SensorSuiteParams& s) {
  return {{"gyro", s.gyro.rate},         {"accelerometer", s.accelerometer.rate}, {"sonar", s.sonar.rate},
          {"optical_flow", s.optical_flow.rate}, {"barometer", s.barometer.rate},  {"mocap", s.mocap.rate}};
}

SensorSuiteInfo DescribeSensors(const SensorSuiteParams& p, double ground_z) {
  SensorSuiteInfo info;
  info.gyro_rate = p.gyro.rate;
  info.accel_rate = p.accelerometer.rate;
  info.sonar_rate = p.sonar.enabled ? p.sonar.rate : 0.0;
  info.flow_rate = p.optical_flow.enabled ? p.optical_flow.rate : 0.0;
  info.baro_rate = p.barometer.enabled ? p.barometer.rate : 0.0;
  info.mocap_rate = p.mocap.enabled ? p.mocap.rate : 0.0;
  info.sonar_position_B = p.sonar.position_B;
  info.flow_position_B = p.optical_flow.position_B;
  info.ground_z = ground_z;
  return info;
}

Vector3d SpecificForce(const Quaterniond& q_IB, const Vector3d& a_I, double gravity) {
  // The accelerometer measures every force but gravity, per unit mass, in B (docs/design.md §11).
  return q_IB.conjugate() * (a_I - gravity * Vector3d::UnitZ());
}

Vector2d OpticalFlow(const Vector3d& v_B, const Vector3d& w_B, double distance) {
  // A ground point at r_B = d e3 seen from the moving, rotating body has ṙ_B = −v_B − w_B × r_B;
  // its line of sight turns at ω = r × ṙ / |r|² = −(e3 × v_B)/d − (w_B − (w_B·e3) e3).
  return {v_B.y() / distance - w_B.x(), -v_B.x() / distance - w_B.y()};
}

template <class T>
bool SensorSuite::Channel<T>::Due(double t) const {
  return t >= static_cast<double>(next_tick) / rate - kTickTolerance;
}

template <class T>
void SensorSuite::Channel<T>::Push(long k, const T& value, bool valid) {
  line.push_back(Entry{k, value, valid});
  ++next_tick;  // one tick per control step at most: the configuration rejects faster sensors
}

template <class T>
bool SensorSuite::Channel<T>::Output(long k, T& value, bool& valid, bool& fresh) {
  const long arrived = k - delay_steps;  // readings taken at or before this step have arrived
  while (line.size() >= 2 && line[1].step <= arrived) line.pop_front();
  if (line.empty() || line.front().step > arrived) {
    valid = fresh = false;
    return false;
  }
  value = line.front().value;
  valid = line.front().valid;
  fresh = line.front().step == arrived;
  return true;
}

SensorSuite::SensorSuite(const SensorSuiteParams& params, double ts, double gravity, double ground_z)
    : p_(params),
      ts_(ts),
      gravity_(gravity),
      ground_z_(ground_z),
      gyro_(StreamSeed(params.seed, 0), StreamSeed(params.seed, 6)),
      accel_(StreamSeed(params.seed, 1), StreamSeed(params.seed, 7)),
      sonar_rng_(StreamSeed(params.seed, 2)),
      flow_rng_(StreamSeed(params.seed, 3)),
      baro_rng_(StreamSeed(params.seed, 4)),
      mocap_rng_(StreamSeed(params.seed, 5)),
      baro_bias_(params.barometer.bias) {
  gyro_.bias = p_.gyro.bias;
  accel_.bias = p_.accelerometer.bias;
  if (p_.calibration.enabled) {
    // The start-up calibration (docs/design.md §13.3) removes the turn-on bias and leaves the mean
    // of its own white noise over its samples (drawn as that mean: one normal of 1σ N √rate/√n per
    // axis, from a stream of its own) and, for the accelerometer, the floor's tilt: resting tilted
    // it reads R_floorᵀ(0, 0, −g), which the calibration takes for the level reading.
    NormalRandom cal_rng(StreamSeed(params.seed, 8));
    const double n = static_cast<double>(p_.calibration.samples);
    const Vector3d gyro_mean_noise = p_.gyro.noise_density * std::sqrt(p_.gyro.rate / n) * cal_rng.Normal3();
    const Vector3d accel_mean_noise = p_.accelerometer.noise_density * std::sqrt(p_.accelerometer.rate / n) * cal_rng.Normal3();
    const Quaterniond q_floor = QuaternionFromEulerZyx(p_.calibration.floor_tilt.x(), p_.calibration.floor_tilt.y(), 0.0);
    const Vector3d level = SpecificForce(Quaterniond::Identity(), Vector3d::Zero(), gravity);
    const Vector3d tilted = SpecificForce(q_floor, Vector3d::Zero(), gravity);
    gyro_.bias = -gyro_mean_noise;
    accel_.bias = level - tilted - accel_mean_noise;
  }
  SetUpVibration(p_.gyro, gyro_);
  SetUpVibration(p_.accelerometer, accel_);
  gyro_ch_.rate = p_.gyro.rate;
  gyro_ch_.delay_steps = p_.gyro.delay_steps;
  accel_ch_.rate = p_.accelerometer.rate;
  accel_ch_.delay_steps = p_.accelerometer.delay_steps;
  sonar_ch_.rate = p_.sonar.rate;
  sonar_ch_.delay_steps = p_.sonar.delay_steps;
  flow_ch_.rate = p_.optical_flow.rate;
  flow_ch_.delay_steps = p_.optical_flow.delay_steps;
  baro_ch_.rate = p_.barometer.rate;
  baro_ch_.delay_steps = p_.barometer.delay_steps;
  mocap_ch_.rate = p_.mocap.rate;
  mocap_ch_.delay_steps = p_.mocap.delay_steps;
}

void SensorSuite::SetUpVibration(const InertialSensorParams& p, InertialState& s) {
  if (!p.vibration.enabled()) return;
  // The resonance's poles r e^{±iθ}: x_k = a1 x_{k−1} + a2 x_{k−2} + g n_k, whose stationary
  // variance for unit n is (1 − a2) / ((1 + a2)((1 − a2)² − a1²)) (an AR(2) process).
  const double theta = 2.0 * M_PI * p.vibration.frequency / p.rate;
  const double r = std::exp(-M_PI * p.vibration.bandwidth / p.rate);
  s.a1 = 2.0 * r * std::cos(theta);
  s.a2 = -r * r;
  const double var = (1.0 - s.a2) / ((1.0 + s.a2) * ((1.0 - s.a2) * (1.0 - s.a2) - s.a1 * s.a1));
  s.vib_gain = p.vibration.sigma / std::sqrt(var);
  // Start in the stationary distribution (lag-1 correlation a1/(1 − a2)), not from rest.
  const double rho1 = s.a1 / (1.0 - s.a2);
  const Vector3d n1 = s.vibration_rng.Normal3(), n2 = s.vibration_rng.Normal3();
  s.vib_2 = p.vibration.sigma.cwiseProduct(n1);
  s.vib_1 = rho1 * s.vib_2 + std::sqrt(1.0 - rho1 * rho1) * p.vibration.sigma.cwiseProduct(n2);
}

Vector3d SensorSuite::MeasureInertial(const InertialSensorParams& p, InertialState& s, const Vector3d& truth,
                                      double rotor_speed) {
  // White noise of density N sampled at f has 1σ = N √f; the bias walks by rw/√f per sample.
  const Vector3d noise = p.noise_density * std::sqrt(p.rate) * s.rng.Normal3();
  const Vector3d walk = s.rng.Normal3();
  Vector3d m = truth + s.bias + noise;
  if (p.vibration.enabled()) {
    const Vector3d v = s.a1 * s.vib_1 + s.a2 * s.vib_2 + s.vib_gain.cwiseProduct(s.vibration_rng.Normal3());
    s.vib_2 = s.vib_1;
    s.vib_1 = v;
    const double scale = rotor_speed / p.vibration.reference_speed;
    m += scale * scale * v;
  }
  s.bias += p.bias_random_walk / std::sqrt(p.rate) * walk;
  for (int i = 0; i < 3; ++i) m[i] = Quantise(std::clamp(m[i], -p.range, p.range), p.resolution);
  return m;
}

SensorReadings SensorSuite::Sample(long k, const State& x, const Vector3d& a_I) {
  const double t = static_cast<double>(k) * ts_;
  const Matrix3d R_IB = x.q_IB.toRotationMatrix();
  const double cos_tilt = R_IB(2, 2);                 // e3 · z_B
  // Height above the ground plane (NED) of a point mounted at r_B: ground_z − (z + e3·R_IB r_B).
  auto height_of = [&](const Vector3d& r_B) {
    return r_B.isZero() ? ground_z_ - x.p_I.z() : ground_z_ - x.p_I.z() - (R_IB * r_B).z();
  };
  SensorReadings r;

  const double rotor_speed = x.rotor_speed.mean();  // rad/s, what the vibration grows with
  if (gyro_ch_.Due(t)) gyro_ch_.Push(k, MeasureInertial(p_.gyro, gyro_, x.w_B, rotor_speed), true);
  gyro_ch_.Output(k, r.gyro_B, r.gyro_valid, r.gyro_fresh);

  if (accel_ch_.Due(t))
    accel_ch_.Push(k, MeasureInertial(p_.accelerometer, accel_, SpecificForce(x.q_IB, a_I, gravity_), rotor_speed), true);
  accel_ch_.Output(k, r.accel_B, r.accel_valid, r.accel_fresh);

  if (p_.sonar.enabled) {
    if (sonar_ch_.Due(t)) {
      // Every tick draws the same deviates, valid or not, so the stream never shifts.
      const double noise = p_.sonar.noise_density * std::sqrt(p_.sonar.rate) * sonar_rng_.Normal();
      const bool dropped = sonar_rng_.Uniform() < p_.sonar.dropout_probability;
      const bool in_cone = cos_tilt > std::cos(p_.sonar.max_tilt);
      const double height = height_of(p_.sonar.position_B);
      const double range = in_cone ? Quantise(height / cos_tilt + noise, p_.sonar.resolution) : 0.0;
      const bool valid = in_cone && !dropped && range >= p_.sonar.min_range && range <= p_.sonar.max_range;
      sonar_ch_.Push(k, valid ? range : 0.0, valid);
    }
    sonar_ch_.Output(k, r.sonar_range, r.sonar_valid, r.sonar_fresh);
  }

  if (p_.optical_flow.enabled) {
    if (flow_ch_.Due(t)) {
      const double sigma = p_.optical_flow.noise_density * std::sqrt(p_.optical_flow.rate);
      const double n1 = flow_rng_.Normal();
      const double n2 = flow_rng_.Normal();
      const Vector3d& r_cam = p_.optical_flow.position_B;
      const double height = height_of(r_cam);
      bool valid = cos_tilt > 0.0 && height >= p_.optical_flow.min_height;
      Vector2d flow = Vector2d::Zero();
      if (valid) {
        Vector3d v_cam_B = R_IB.transpose() * x.v_I;
        if (!r_cam.isZero()) v_cam_B += x.w_B.cross(r_cam);
        flow = OpticalFlow(v_cam_B, x.w_B, height / cos_tilt) + sigma * Vector2d(n1, n2);
        valid = flow.cwiseAbs().maxCoeff() <= p_.optical_flow.max_flow;
      }
      flow_ch_.Push(k, valid ? flow : Vector2d::Zero(), valid);
    }
    flow_ch_.Output(k, r.flow_B, r.flow_valid, r.flow_fresh);
  }

  if (p_.barometer.enabled) {
    if (baro_ch_.Due(t)) {
      const BarometerParams& b = p_.barometer;
      const double noise = b.noise_density * std::sqrt(b.rate) * baro_rng_.Normal();
      const double walk = baro_rng_.Normal();
      const double altitude = Quantise(-x.p_I.z() + baro_bias_ + noise, b.resolution);
      baro_bias_ += b.bias_random_walk / std::sqrt(b.rate) * walk;
      baro_ch_.Push(k, altitude, true);
    }
    baro_ch_.Output(k, r.baro_altitude, r.baro_valid, r.baro_fresh);
  }

  if (p_.mocap.enabled) {
    if (mocap_ch_.Due(t)) {
      const double sqrt_rate = std::sqrt(p_.mocap.rate);
      const Vector3d dp = p_.mocap.position_noise_density * sqrt_rate * mocap_rng_.Normal3();
      const Vector3d dq = p_.mocap.attitude_noise_density * sqrt_rate * mocap_rng_.Normal3();
      mocap_ch_.Push(k, Pose{x.p_I + dp, Plus(x.q_IB, dq)}, true);
    }
    Pose pose{Vector3d::Zero(), Quaterniond::Identity()};
    mocap_ch_.Output(k, pose, r.mocap_valid, r.mocap_fresh);
    r.mocap_p_I = pose.p_I;
    r.mocap_q_IB = pose.q_IB;
  }
  return r;
}

}  // namespace mambosim
