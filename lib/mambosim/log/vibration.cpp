#include <mambosim/log/vibration.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <mambosim/io/config_error.h>
#include <mambosim/log/replay.h>

namespace mambosim {

std::vector<TimeWindow> HoverWindows(const FlightLog& log, double settle, double min_length) {
  const Eigen::MatrixXd& p = log.Channel("reference.position", "the hover windows");
  const Eigen::MatrixXd& yaw = log.Channel("reference.yaw", "the hover windows");
  const bool have_takeoff = log.Has("flags.takeoff");
  std::vector<TimeWindow> out;
  const Eigen::Index n = log.size();
  double changed = log.t[0];
  auto close = [&](double end) {
    if (end - (changed + settle) >= min_length) out.push_back({changed + settle, end});
  };
  for (Eigen::Index k = 1; k < n; ++k) {
    const bool takeoff = have_takeoff && log.channels.at("flags.takeoff")(k, 0) > 0.5;
    const bool change = takeoff || (p.row(k) - p.row(k - 1)).cwiseAbs().maxCoeff() > 0.0 || yaw(k, 0) != yaw(k - 1, 0);
    if (change) {
      close(log.t[k]);
      changed = log.t[k];
    }
  }
  close(log.t[n - 1] + 1.0 / log.rate);
  return out;
}

Psd WelchPsd(const Eigen::VectorXd& x, double fs, int segment) {
  const int m = segment;
  const int bins = m / 2 + 1;
  Psd psd;
  psd.f = Eigen::VectorXd::LinSpaced(bins, 0.0, fs / 2.0);
  psd.density = Eigen::VectorXd::Zero(bins);
  if (x.size() < m) return psd;
  Eigen::VectorXd w(m);
  for (int i = 0; i < m; ++i) w[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / m);  // periodic Hann
  const double u = w.squaredNorm();
  int count = 0;
  for (Eigen::Index start = 0; start + m <= x.size(); start += m / 2, ++count) {
    Eigen::VectorXd seg = x.segment(start, m);
    seg.array() -= seg.mean();
    seg = seg.cwiseProduct(w);
    for (int b = 0; b < bins; ++b) {
      std::complex<double> acc = 0.0;
      for (int i = 0; i < m; ++i) acc += seg[i] * std::polar(1.0, -2.0 * M_PI * b * i / m);
      // One-sided: the interior bins carry their negative-frequency twins.
      const double scale = (b == 0 || (m % 2 == 0 && b == m / 2)) ? 1.0 : 2.0;
      psd.density[b] += scale * std::norm(acc) / (fs * u);
    }
  }
  psd.density /= count;
  return psd;
}

BandStats Band(const Psd& psd, double f_lo, double f_hi) {
  const double df = psd.f.size() > 1 ? psd.f[1] - psd.f[0] : 1.0;
  double p0 = 0.0, p1 = 0.0;
  for (Eigen::Index b = 0; b < psd.f.size(); ++b)
    if (psd.f[b] >= f_lo && psd.f[b] <= f_hi) {
      p0 += psd.density[b] * df;
      p1 += psd.f[b] * psd.density[b] * df;
    }
  BandStats s;
  if (p0 <= 0.0) return s;
  s.sigma = std::sqrt(p0);
  s.centre = p1 / p0;
  double p2 = 0.0;
  for (Eigen::Index b = 0; b < psd.f.size(); ++b)
    if (psd.f[b] >= f_lo && psd.f[b] <= f_hi) p2 += (psd.f[b] - s.centre) * (psd.f[b] - s.centre) * psd.density[b] * df;
  s.width = 2.0 * std::sqrt(p2 / p0);
  return s;
}

void AxisBands(const Eigen::MatrixXd& readings, double rate, BandStats out[3], Psd psd[3]) {
  for (int a = 0; a < 3; ++a) {
    psd[a] = WelchPsd(readings.col(a), rate);
    out[a] = Band(psd[a], kVibrationBandLow, rate / 2.0);
  }
}

VibrationStats LogVibration(const FlightLog& log, const std::vector<TimeWindow>& windows, double command_to_speed_sq) {
  const Eigen::MatrixXd& acc = log.Channel("sensors.accelerometer", "the vibration statistics");
  const Eigen::MatrixXd& gyr = log.Channel("sensors.gyro", "the vibration statistics");
  const Eigen::MatrixXd& cmd = log.Channel("commands.motors", "the vibration statistics");
  if (windows.empty()) throw ConfigError(log.file, 0, "reference", "no hover window (a constant reference held for long enough)");
  VibrationStats v;
  Psd* acc_psd = v.accel_psd;
  Psd* gyr_psd = v.gyro_psd;
  double speed = 0.0;
  long samples = 0;
  for (const TimeWindow& w : windows) {
    const Eigen::Index a = log.IndexAt(w.start), b = log.IndexAt(w.end);
    const double weight = static_cast<double>(b - a);
    for (int axis = 0; axis < 3; ++axis) {
      const Psd pa = WelchPsd(acc.col(axis).segment(a, b - a), log.rate), pg = WelchPsd(gyr.col(axis).segment(a, b - a), log.rate);
      if (acc_psd[axis].f.size() == 0) {
        acc_psd[axis] = {pa.f, Eigen::VectorXd::Zero(pa.f.size())};
        gyr_psd[axis] = {pg.f, Eigen::VectorXd::Zero(pg.f.size())};
      }
      acc_psd[axis].density += weight * pa.density;
      gyr_psd[axis].density += weight * pg.density;
    }
    for (Eigen::Index k = a; k < b; ++k) speed += cmd.row(k).unaryExpr([&](double c) { return std::sqrt(command_to_speed_sq * c); }).mean();
    samples += b - a;
  }
  for (int axis = 0; axis < 3; ++axis) {
    acc_psd[axis].density /= static_cast<double>(samples);
    gyr_psd[axis].density /= static_cast<double>(samples);
    v.accel[axis] = Band(acc_psd[axis], kVibrationBandLow, log.rate / 2.0);
    v.gyro[axis] = Band(gyr_psd[axis], kVibrationBandLow, log.rate / 2.0);
  }
  v.rotor_speed = speed / static_cast<double>(samples);
  v.seconds = static_cast<double>(samples) / log.rate;
  return v;
}

CalibrationResidual HoverCalibrationResidual(const FlightLog& log, const std::vector<TimeWindow>& windows, double gravity) {
  if (windows.empty()) throw ConfigError(log.file, 0, "reference", "no hover window (a constant reference held for long enough)");
  const CalibratedImu imu = CalibrateImu(log, gravity);
  CalibrationResidual r;
  long samples = 0;
  for (const TimeWindow& w : windows) {
    const Eigen::Index a = log.IndexAt(w.start), b = log.IndexAt(w.end);
    r.hover_mean += imu.accel_B.middleRows(a, b - a).colwise().sum().transpose();
    samples += b - a;
  }
  r.hover_mean /= static_cast<double>(samples);
  const double pitch = std::asin(std::clamp(-r.hover_mean.x() / gravity, -1.0, 1.0));
  const double roll = std::asin(std::clamp(r.hover_mean.y() / (gravity * std::cos(pitch)), -1.0, 1.0));
  r.floor_tilt = Eigen::Vector2d(roll, pitch);
  return r;
}

VibrationStats SimulatedHoverVibration(const SensorSuiteParams& sensors, double ts, double gravity, double seconds,
                                       double rotor_speed) {
  SensorSuite suite(sensors, ts, gravity, 1.0e3);  // the ground far below: only the IMU matters here
  State x;
  x.p_I = Vector3d(0.0, 0.0, -1.0);
  x.rotor_speed.setConstant(rotor_speed);
  const long n = static_cast<long>(std::lround(seconds / ts));
  Eigen::MatrixXd acc(n, 3), gyr(n, 3);
  for (long k = 0; k < n; ++k) {
    const SensorReadings r = suite.Sample(k, x, Vector3d::Zero());
    acc.row(k) = r.accel_B.transpose();
    gyr.row(k) = r.gyro_B.transpose();
  }
  VibrationStats v;
  AxisBands(acc, 1.0 / ts, v.accel, v.accel_psd);
  AxisBands(gyr, 1.0 / ts, v.gyro, v.gyro_psd);
  v.rotor_speed = rotor_speed;
  v.seconds = seconds;
  return v;
}

namespace {

// The band statistics over [f_lo, fs/2] of the resonance VibrationParams draws (sense/sensors.h),
// from its spectrum S(f) ∝ 1/|1 − a1 e^{−iω} − a2 e^{−2iω}|², ω = 2π f/fs, and the fraction of
// its variance inside the band.
struct ModelBand {
  double centre, width, fraction;
};
ModelBand ResonanceBand(double fs, double frequency, double bandwidth, double f_lo) {
  const double theta = 2.0 * M_PI * frequency / fs, r = std::exp(-M_PI * bandwidth / fs);
  const double a1 = 2.0 * r * std::cos(theta), a2 = -r * r;
  constexpr int kPoints = 4000;
  double all = 0.0, p0 = 0.0, p1 = 0.0, p2 = 0.0;
  for (int i = 0; i <= kPoints; ++i) {
    const double f = 0.5 * fs * i / kPoints, w = 2.0 * M_PI * f / fs;
    const std::complex<double> d = 1.0 - a1 * std::polar(1.0, -w) - a2 * std::polar(1.0, -2.0 * w);
    const double sf = 1.0 / std::norm(d);
    all += sf;
    if (f >= f_lo) {
      p0 += sf;
      p1 += f * sf;
      p2 += f * f * sf;
    }
  }
  const double c = p1 / p0;
  return {c, 2.0 * std::sqrt(std::max(p2 / p0 - c * c, 0.0)), p0 / all};
}

}  // namespace

VibrationParams FitVibration(const BandStats stats[3], double rotor_speed, double fs) {
  VibrationParams p;
  double centre = 0.0, width = 0.0, weight = 0.0;
  for (int a = 0; a < 3; ++a) {
    // One band shape per sensor: the variance-weighted centre and width of its axes.
    const double w = stats[a].sigma * stats[a].sigma;
    centre += w * stats[a].centre;
    width += w * stats[a].width;
    weight += w;
  }
  if (weight <= 0.0) return p;
  centre /= weight;
  width /= weight;
  // The resonance whose in-band centre and width are the measured ones: a grid over the pole's
  // frequency and bandwidth, then two refinements around the best point.
  double best = std::numeric_limits<double>::infinity(), f_best = centre, b_best = 1.0;
  double f_lo = kVibrationBandLow, f_hi = 0.5 * fs - 0.5, b_lo = 0.2, b_hi = 80.0;
  for (int pass = 0; pass < 3; ++pass) {
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        const double f = f_lo + (f_hi - f_lo) * i / 40.0;
        const double b = b_lo * std::pow(b_hi / b_lo, j / 40.0);
        const ModelBand m = ResonanceBand(fs, f, b, kVibrationBandLow);
        const double e = (m.centre - centre) * (m.centre - centre) + (m.width - width) * (m.width - width);
        if (e < best) {
          best = e;
          f_best = f;
          b_best = b;
        }
      }
    const double df = (f_hi - f_lo) / 20.0, rb = std::pow(b_hi / b_lo, 1.0 / 20.0);
    f_lo = std::max(kVibrationBandLow, f_best - df);
    f_hi = std::min(0.5 * fs - 0.5, f_best + df);
    b_lo = b_best / rb;
    b_hi = b_best * rb;
  }
  p.frequency = f_best;
  p.bandwidth = b_best;
  // Each axis' total 1σ puts the measured σ inside the band.
  const double fraction = ResonanceBand(fs, f_best, b_best, kVibrationBandLow).fraction;
  for (int a = 0; a < 3; ++a) p.sigma[a] = stats[a].sigma / std::sqrt(fraction);
  p.reference_speed = rotor_speed;
  return p;
}

}  // namespace mambosim
