#include <mambosim/log/predict.h>

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <nlopt.h>

#include <mambosim/io/config_error.h>
#include <mambosim/io/number_format.h>
#include <mambosim/math/so3.h>

namespace mambosim {

namespace {

const char* kNeeds = "the plant prediction";

struct LogState {
  const Eigen::MatrixXd &p, &v, &e, &w, &cmd;
  State At(Eigen::Index k) const {
    State x;
    x.p_I = p.row(k).transpose();
    x.v_I = v.row(k).transpose();
    x.q_IB = QuaternionFromEulerZyx(e(k, 0), e(k, 1), e(k, 2));
    x.w_B = w.row(k).transpose();
    return x;
  }
};

State Add(const State& x, const StateDerivative& d, double h) {
  State y = x;
  y.p_I += h * d.p_I_dot;
  y.v_I += h * d.v_I_dot;
  Eigen::Vector4d q(x.q_IB.w(), x.q_IB.x(), x.q_IB.y(), x.q_IB.z());
  q += h * d.q_IB_dot;
  y.q_IB = Quaterniond(q[0], q[1], q[2], q[3]);
  y.w_B += h * d.w_B_dot;
  y.rotor_speed += h * d.rotor_speed_dot;
  return y;
}

// One RK4 step of the plant under a held command and linear drag.
State Step(const VehicleParams& v, const State& x, const Vector4d& cmd, double drag, const Vector3d& torque, double h) {
  auto f = [&](const State& s) {
    Disturbance d;
    d.force_I = -drag * s.v_I;
    d.torque_B = torque;
    return CalcTimeDerivatives(v, s, cmd, d);
  };
  const StateDerivative k1 = f(x), k2 = f(Add(x, k1, h / 2)), k3 = f(Add(x, k2, h / 2)), k4 = f(Add(x, k3, h));
  StateDerivative s;
  s.p_I_dot = (k1.p_I_dot + 2 * k2.p_I_dot + 2 * k3.p_I_dot + k4.p_I_dot) / 6;
  s.v_I_dot = (k1.v_I_dot + 2 * k2.v_I_dot + 2 * k3.v_I_dot + k4.v_I_dot) / 6;
  s.q_IB_dot = (k1.q_IB_dot + 2 * k2.q_IB_dot + 2 * k3.q_IB_dot + k4.q_IB_dot) / 6;
  s.w_B_dot = (k1.w_B_dot + 2 * k2.w_B_dot + 2 * k3.w_B_dot + k4.w_B_dot) / 6;
  s.rotor_speed_dot = (k1.rotor_speed_dot + 2 * k2.rotor_speed_dot + 2 * k3.rotor_speed_dot + k4.rotor_speed_dot) / 6;
  State y = Add(x, s, h);
  y.q_IB.normalize();
  return y;
}

Eigen::Index FirstStart(const FlightLog& log, double from) {
  if (from >= 0.0) return log.IndexAt(log.t[0] + from);
  Eigen::Index k = 0;
  if (log.Has("flags.takeoff")) {
    const Eigen::MatrixXd& f = log.Channel("flags.takeoff", kNeeds);
    while (k < log.size() && f(k, 0) > 0.5) ++k;
  }
  return log.IndexAt(log.t[std::min(k, log.size() - 1)] + 0.5);
}

// The clamped command the motors were sent (the vehicle's range).
Vector4d Held(const VehicleParams& v, const Eigen::MatrixXd& cmd, Eigen::Index k) {
  Vector4d c = cmd.row(k).transpose();
  for (int i = 0; i < 4; ++i) c[i] = std::clamp(c[i], v.command_min, v.command_max);
  return c;
}

// Predicts from every start; calls visit(start, steps, predicted) for each horizon reached.
template <class Visit>
void ForEachPrediction(const FlightLog& log, const VehicleParams& v, double drag, const Vector3d& torque, const std::vector<int>& steps,
                       const PredictionOptions& o, Visit visit) {
  const LogState s{log.Channel("estimate.position", kNeeds), log.Channel("estimate.velocity", kNeeds),
                   log.Channel("estimate.euler", kNeeds), log.Channel("estimate.body_rates", kNeeds),
                   log.Channel("commands.motors", kNeeds)};
  const double h = 1.0 / log.rate;
  const int max_steps = steps.empty() ? 0 : *std::max_element(steps.begin(), steps.end());
  for (Eigen::Index k = std::max<Eigen::Index>(FirstStart(log, o.from), 1); k + max_steps < log.size(); k += o.stride) {
    State x = s.At(k);
    x.rotor_speed = RotorSpeedFromCommand(v, Held(v, s.cmd, k - 1));
    int done = 0;
    for (int j = 1; j <= max_steps; ++j) {
      x = Step(v, x, Held(v, s.cmd, k + j - 1), drag, torque, h);
      for (std::size_t i = 0; i < steps.size(); ++i)
        if (steps[i] == j) visit(k, i, x, s.At(k + j));
      done = j;
    }
    (void)done;
  }
}

std::vector<int> Steps(const FlightLog& log, const std::vector<double>& horizons) {
  std::vector<int> steps;
  for (double hz : horizons) steps.push_back(std::max(1, static_cast<int>(std::lround(hz * log.rate))));
  return steps;
}

}  // namespace

VehicleParams Adjusted(const VehicleParams& v, const PlantAdjustment& a) {
  VehicleParams out = v;
  out.thrust_coefficient *= a.thrust_scale;
  out.torque_coefficient *= a.thrust_scale;
  out.motor_time_constant = a.motor_time_constant;
  return out;
}

PredictionResult PredictAgainstLog(const FlightLog& log, const VehicleParams& vehicle, const PlantAdjustment& a,
                                   const PredictionOptions& o) {
  const VehicleParams v = Adjusted(vehicle, a);
  const std::vector<int> steps = Steps(log, o.horizons);
  const std::size_t n = steps.size();
  std::vector<double> sp(n), sv(n), sa(n), svz(n), cp(n), cv(n), ca(n), cvz(n);
  std::vector<int> count(n);
  const LogState s{log.Channel("estimate.position", kNeeds), log.Channel("estimate.velocity", kNeeds),
                   log.Channel("estimate.euler", kNeeds), log.Channel("estimate.body_rates", kNeeds),
                   log.Channel("commands.motors", kNeeds)};
  const double dt = 1.0 / log.rate;
  ForEachPrediction(log, v, a.drag, a.torque_bias, steps, o, [&](Eigen::Index k, std::size_t i, const State& x, const State& truth) {
    const State x0 = s.At(k);
    const double horizon = steps[i] * dt;
    sp[i] += (x.p_I - truth.p_I).squaredNorm();
    sv[i] += (x.v_I - truth.v_I).squaredNorm();
    svz[i] += std::pow(x.v_I.z() - truth.v_I.z(), 2);
    sa[i] += std::pow(x.q_IB.angularDistance(truth.q_IB), 2);
    // Constant velocity: the position moves on with the velocity at the start, the rest holds.
    cp[i] += (x0.p_I + horizon * x0.v_I - truth.p_I).squaredNorm();
    cv[i] += (x0.v_I - truth.v_I).squaredNorm();
    cvz[i] += std::pow(x0.v_I.z() - truth.v_I.z(), 2);
    ca[i] += std::pow(x0.q_IB.angularDistance(truth.q_IB), 2);
    ++count[i];
  });
  // A horizon no start reaches has no error to report (not an error of 0): the log is too short.
  for (std::size_t i = 0; i < n; ++i)
    if (count[i] == 0)
      throw ConfigError(log.file, 0, "",
                        fmt::format("too short to predict {} s ahead: no start after the take-off phase has that "
                                    "long inside the log ({} s in all)",
                                    FormatShortestString(steps[i] * dt),
                                    FormatShortestString(log.t[log.size() - 1] - log.t[0])));
  PredictionResult r;
  for (std::size_t i = 0; i < n; ++i) {
    const double c = count[i];
    r.plant.push_back({steps[i] * dt, count[i], std::sqrt(sp[i] / c), std::sqrt(sv[i] / c), std::sqrt(sa[i] / c), std::sqrt(svz[i] / c)});
    r.constant_velocity.push_back(
        {steps[i] * dt, count[i], std::sqrt(cp[i] / c), std::sqrt(cv[i] / c), std::sqrt(ca[i] / c), std::sqrt(cvz[i] / c)});
  }
  return r;
}

namespace {

// The residuals the fit minimises: velocity errors at the fit horizon (m/s) and body-rate errors at
// 0.1 s scaled by 0.1 m (1 rad/s of rate error counts as 0.1 m/s), per start and axis.
std::vector<double> Residuals(const FlightLog& log, const VehicleParams& vehicle, const PlantAdjustment& a,
                              const PredictionOptions& o, double fit_horizon) {
  const VehicleParams v = Adjusted(vehicle, a);
  const std::vector<int> steps = Steps(log, {fit_horizon, 0.1});
  std::vector<double> r;
  ForEachPrediction(log, v, a.drag, a.torque_bias, steps, o, [&](Eigen::Index, std::size_t i, const State& x, const State& truth) {
    if (i == 0)
      for (int c = 0; c < 3; ++c) r.push_back(x.v_I[c] - truth.v_I[c]);
    else
      for (int c = 0; c < 3; ++c) r.push_back(0.1 * (x.w_B[c] - truth.w_B[c]));
  });
  return r;
}

double SumSq(const std::vector<double>& r) {
  double s = 0.0;
  for (double x : r) s += x * x;
  return s;
}

struct FitContext {
  const FlightLog* log;
  const VehicleParams* vehicle;
  const PredictionOptions* o;
  double horizon;
  int evaluations = 0;
};

constexpr int kParams = 6;
constexpr double kTorqueUnit = 1e-4;  // N·m: the torque bias is searched in these units
PlantAdjustment FromVector(const double* x) {
  return {x[0], x[1], x[2], Vector3d(x[3], x[4], x[5]) * kTorqueUnit};
}

double Objective(unsigned, const double* x, double*, void* data) {
  auto* c = static_cast<FitContext*>(data);
  ++c->evaluations;
  return SumSq(Residuals(*c->log, *c->vehicle, FromVector(x), *c->o, c->horizon));
}

}  // namespace

Vector3d TrimTorque(const FlightLog& log, const VehicleParams& vehicle) {
  const Eigen::MatrixXd& cmd = log.Channel("commands.motors", kNeeds);
  Vector3d tau = Vector3d::Zero();
  Eigen::Index count = 0;
  for (Eigen::Index k = FirstStart(log, -1.0); k < log.size(); ++k, ++count)
    tau += RotorWrench(vehicle, RotorSpeedFromCommand(vehicle, Held(vehicle, cmd, k))).tau_B;
  return count > 0 ? Vector3d(-tau / static_cast<double>(count)) : Vector3d::Zero();
}

PlantFit FitPlant(const FlightLog& log, const VehicleParams& vehicle, const PredictionOptions& o, double fit_horizon) {
  FitContext ctx{&log, &vehicle, &o, fit_horizon};
  const PlantAdjustment shipped{1.0, vehicle.motor_time_constant, 0.0, Vector3d::Zero()};
  if (Residuals(log, vehicle, shipped, o, fit_horizon).empty())  // nothing to fit to
    throw ConfigError(log.file, 0, "",
                      fmt::format("too short to fit: no start after the take-off phase has {} s inside the log",
                                  FormatShortestString(fit_horizon)));
  const Vector3d trim = TrimTorque(log, vehicle) / kTorqueUnit;
  double x[kParams] = {shipped.thrust_scale, shipped.motor_time_constant, shipped.drag, trim.x(), trim.y(), trim.z()};
  const double lo[kParams] = {0.5, 0.0, 0.0, -50.0, -50.0, -50.0}, hi[kParams] = {1.5, 0.1, 0.5, 50.0, 50.0, 50.0};
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, kParams);
  nlopt_set_lower_bounds(opt, lo);
  nlopt_set_upper_bounds(opt, hi);
  nlopt_set_min_objective(opt, Objective, &ctx);
  const double step[kParams] = {0.05, 0.005, 0.02, 1.0, 1.0, 1.0};
  nlopt_set_initial_step(opt, step);
  nlopt_set_xtol_rel(opt, 1e-5);
  nlopt_set_maxeval(opt, 600);
  double best = 0.0;
  const nlopt_result res = nlopt_optimize(opt, x, &best);
  nlopt_destroy(opt);
  if (res < 0) throw std::runtime_error("fit: NLopt failed (" + std::to_string(static_cast<int>(res)) + ")");

  PlantFit fit;
  const PlantAdjustment a = FromVector(x);
  const std::vector<double> r0 = Residuals(log, vehicle, shipped, o, fit_horizon), r = Residuals(log, vehicle, a, o, fit_horizon);
  const double n = static_cast<double>(r.size());
  fit.residuals = static_cast<int>(r.size());
  fit.rms_before = std::sqrt(SumSq(r0) / n);
  fit.rms_after = std::sqrt(SumSq(r) / n);
  // Gauss–Newton covariance σ² (JᵀJ)⁻¹ by central differences, σ² the residual variance with the
  // sample count cut to n (1 − ρ)/(1 + ρ) for residuals correlated from one start to the next (ρ
  // their lag-1 correlation along each series of one axis and kind).
  Eigen::MatrixXd J(r.size(), kParams);
  const double dx[kParams] = {1e-3, 5e-4, 1e-3, 0.1, 0.1, 0.1};
  for (int p = 0; p < kParams; ++p) {
    double xp[kParams], xm[kParams];
    std::copy(x, x + kParams, xp);
    std::copy(x, x + kParams, xm);
    xp[p] += dx[p];
    xm[p] = std::max(lo[p], xm[p] - dx[p]);
    const std::vector<double> rp = Residuals(log, vehicle, FromVector(xp), o, fit_horizon),
                              rm = Residuals(log, vehicle, FromVector(xm), o, fit_horizon);
    for (std::size_t i = 0; i < r.size(); ++i) J(static_cast<Eigen::Index>(i), p) = (rp[i] - rm[i]) / (xp[p] - xm[p]);
  }
  double num = 0.0, den = 0.0;
  for (std::size_t i = 6; i < r.size(); ++i) {
    num += r[i] * r[i - 6];
    den += r[i] * r[i];
  }
  const double rho = den > 0.0 ? std::clamp(num / den, 0.0, 0.99) : 0.0;
  const double n_eff = n * (1.0 - rho) / (1.0 + rho);
  const double s2 = SumSq(r) / std::max(n_eff - kParams, 1.0);
  const Eigen::MatrixXd cov = s2 * (J.transpose() * J).inverse() * (n / n_eff);
  const char* names[] = {"thrust_scale", "motor_time_constant", "drag", "torque_bias_x", "torque_bias_y", "torque_bias_z"};
  const char* units[] = {"", "s", "kg/s", "N·m", "N·m", "N·m"};
  const double shipped_values[kParams] = {1.0, vehicle.motor_time_constant, 0.0, 0.0, 0.0, 0.0};
  for (int p = 0; p < kParams; ++p) {
    const double unit = p >= 3 ? kTorqueUnit : 1.0;
    fit.parameters.push_back({names[p], units[p], x[p] * unit, unit * std::sqrt(std::max(cov(p, p), 0.0)), shipped_values[p]});
  }
  fit.equivalent_mass = vehicle.mass / x[0];
  fit.equivalent_mass_sigma = vehicle.mass * fit.parameters[0].sigma / (x[0] * x[0]);
  fit.evaluations = ctx.evaluations;
  fit.before = PredictAgainstLog(log, vehicle, shipped, o);
  fit.after = PredictAgainstLog(log, vehicle, a, o);
  return fit;
}

}  // namespace mambosim
