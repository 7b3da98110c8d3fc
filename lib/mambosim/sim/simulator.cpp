#include <mambosim/sim/simulator.h>

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include <mambosim/io/text_file.h>
#include <mambosim/math/check.h>

namespace mambosim {

namespace {

// Maps the pages of a fresh buffer in one call instead of one page fault per page on first write
// (docs/design.md §14). Best effort: kernels before 5.14 reject MADV_POPULATE_WRITE and the
// faults happen as before.
void PrefaultForWriting(void* data, std::size_t bytes) {
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + page - 1) / page * page;
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) / page * page;
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
}

}  // namespace

PidParams InnerLoopGains(const SimOptions& o) {
  PidParams p = o.inner_loops;
  p.ts = o.ts;
  return p;
}

Simulator::Simulator(const VehicleParams& plant, const VehicleParams& model, const Reference& ref,
                     const SimOptions& options, const SampleOutput& output, const ReferenceSamples* samples)
    : plant_(plant),
      ref_(ref),
      options_(options),
      output_(output),
      samples_(samples),
      with_rotors_(plant.motor_time_constant > 0.0),
      n_steps_(static_cast<long>(std::llround(options.duration / options.ts))),
      // The controller's wrench → motor commands: mixed with the controller's model (the flight
      // software's), clamped to the plant's command range (the hardware's), docs/design.md §3.
      allocator_(model, plant),
      loads_(MakeLoadElements(plant, options.effects.aerodynamics ? &*options.effects.aerodynamics : nullptr,
                              options.environment.ground ? &*options.environment.ground : nullptr)),
      inner_loops_(InnerLoopGains(options), model) {
  // The reference and its flat state at t_k = k·ts: from the shared samples, or evaluated here.
  if (samples_ && !samples_->Covers(options_.ts, n_steps_, plant_.gravity, options_.reference_attitude)) samples_ = nullptr;
  if (samples_) {
    const FlatOutput f0 = ref_.Evaluate(0.0);
    const FlatOutput& s0 = samples_->at(0).flat;
    MAMBOSIM_CHECK(f0.p_I == s0.p_I && f0.v_I == s0.v_I && f0.a_I == s0.a_I && f0.j_I == s0.j_I && f0.yaw == s0.yaw,
                   "Simulate: the reference samples are not this reference's");
  }
  for (const auto& e : loads_) loads_use_attitude_ = loads_use_attitude_ || e->uses_attitude();
  const int n = with_rotors_ ? layout::kFullSize : layout::kRigidSize;
  integrator_ = std::make_unique<CvodeIntegrator>(
      n, [this](double t, const double* y, double* ydot) { Rhs(t, y, ydot); }, options_.integration.cvode);
  y_dot_.resize(n);
}

Simulator::~Simulator() = default;

const FlatReference& Simulator::ReferenceAt(long k) {
  if (samples_) return samples_->at(k);
  evaluated_ = EvaluateFlatReference(ref_, static_cast<double>(k) * options_.ts, plant_.gravity,
                                     options_.reference_attitude);
  return evaluated_;
}

// The logged q_ref: a reference without an attitude throws FlatnessError here, saying why.
Quaterniond Simulator::ReferenceAttitude(const FlatReference& r) const {
  return r.unit_state ? r.unit_state->q_IB
                      : FlatToState(r.flat, plant_.mass, plant_.gravity, options_.reference_attitude).q_IB;
}

void Simulator::Rhs(double t, const double* y, double* ydot) {
  const State x = UnpackState(y, with_rotors_);
  const DisturbanceOptions& dist = options_.effects.disturbance;
  Disturbance d;
  d.torque_B = dist.torque_B;
  const Vector3d wind_I = wind_ ? wind_->VelocityAt(t, x.p_I) : dist.wind_I;
  d.force_I = dist.force_I - dist.drag_coefficient * (x.v_I - wind_I);
  if (!loads_.empty()) {
    Matrix3d R_IB;
    Vector4d omega;
    LoadContext c{t, x, wind_I, nullptr, nullptr};
    if (loads_use_attitude_) {
      R_IB = x.q_IB.normalized().toRotationMatrix();
      // The rotor speeds the plant uses (CalcTimeDerivatives): the state's, or the static map's.
      omega = with_rotors_ ? x.rotor_speed : allocator_.RotorSpeed(held_cmd_);
      c.R_IB = &R_IB;
      c.rotor_speed = &omega;
    }
    for (const auto& e : loads_) e->AddTo(c, d);
  }
  PackDerivative(CalcTimeDerivatives(plant_, x, held_cmd_, d), with_rotors_, ydot);
}

// The plant's acceleration at t_k, from its derivative (not by differencing): what the
// accelerometer feels just before the new command, under the command held over the last period.
Vector3d Simulator::AccelerationAt(long k) {
  const Vector4d held = held_cmd_;
  // Before the first command the static map (τ_m = 0) spins the rotors at the initial speeds.
  if (k == 0 && !with_rotors_) held_cmd_ = allocator_.CommandForRotorSpeed(x0_.rotor_speed);
  Rhs(static_cast<double>(k) * options_.ts, y_.data(), y_dot_.data());
  held_cmd_ = held;
  return y_dot_.segment<3>(layout::kV);
}

void Simulator::Emit(const Sample& s) {
  if (output_.keep_log) result_.log.push_back(s);
  if (output_.sink) output_.sink(s);
}

void Simulator::End(RunStatus status, std::string message) {
  result_.status = status;
  result_.message = std::move(message);
  result_.cvode = integrator_->stats();
  done_ = true;
}

void Simulator::Fail(RunStatus status, const std::string& what) {
  // `what` comes from a controller's or estimator's exception (a plugin's or a Python class's
  // message): any bytes. metrics.json holds only UTF-8, and the console no escape sequences.
  End(status, fmt::format("t = {:.4f} s: {}", sample_.t, Printable(what, /*keep_lines=*/true)));
}

bool Simulator::Reset(const State& x0) {
  result_ = SimResult{};
  sample_ = Sample{};
  estimate_ = &x_;
  done_ = false;
  k_ = 0;
  x0_ = x0;
  x_ = x0;
  if (output_.keep_log) {
    result_.log.reserve(static_cast<size_t>(n_steps_ + 1));
    PrefaultForWriting(result_.log.data(), result_.log.capacity() * sizeof(Sample));
  }
  held_cmd_ = Vector4d::Zero();
  // The wind field (mean, gust, Dryden turbulence); none = only disturbance.wind_I.
  wind_.reset();
  if (options_.environment.wind) wind_ = std::make_unique<MilSpecWind>(*options_.environment.wind, options_.effects.disturbance.wind_I, options_.ts);
  y_ = PackState(x0, with_rotors_);
  integrator_->Reset(0.0, y_);
  // What the controller sees: the (delayed, noisy) truth, or onboard sensing and estimation
  // (docs/design.md §11) from the sensors' view of the ground plane.
  const double sensed_ground_z = options_.termination.ground_z.value_or(0.0);
  estimator_ = MakeEstimator(options_.sensing.estimator, options_.sensing.truth, options_.sensing.suite, options_.ts, plant_.gravity,
                             sensed_ground_z);
  estimator_->Reset(x0);
  readings_ = estimator_->readings();
  // Actuation delay: the command computed at t_k is held over [t_{k+n}, t_{k+n+1}). Until the
  // first one arrives the motors hold the command of the initial rotor speeds (ω² / (ω²/cmd)).
  pending_cmds_.assign(static_cast<std::size_t>(options_.effects.actuator.delay_steps),
                       allocator_.Clamp(allocator_.CommandForRotorSpeed(x0.rotor_speed)));
  inner_loops_.Reset();
  monitor_.emplace(options_.termination, options_.environment.ground ? &*options_.environment.ground : nullptr);
  if (const auto end = monitor_->Check(x0, 0.0)) {
    // The run cannot start: log the initial state and say why.
    sample_.x = x0;
    sample_.ref = ref_.Evaluate(0.0);
    Emit(sample_);
    End(end->status, fmt::format("t = 0 s (initial state): {}", end->message));
    return false;
  }
  return true;
}

bool Simulator::Observe() {
  MAMBOSIM_CHECK(!done_, "Simulator::Observe: the run has ended (Reset starts another)");
  const double t = static_cast<double>(k_) * options_.ts;
  if (wind_) wind_->Advance(k_);
  // With the static map (τ_m = 0) rotor speeds follow the held command; before the first
  // command they are the initial state's.
  if (!with_rotors_ && k_ > 0) x_.rotor_speed = allocator_.RotorSpeed(held_cmd_);
  // Every field a step sets is set at every step (the options do not change between resets),
  // so the sample is not made afresh (Reset does that).
  sample_.t = t;
  sample_.x = x_;
  reference_ = &ReferenceAt(k_);
  sample_.ref = reference_->flat;
  if (wind_) sample_.wind_I = wind_->VelocityAt(t, x_.p_I);
  try {
    sample_.q_ref = ReferenceAttitude(*reference_);
    estimate_ = &estimator_->Estimate(k_, x_, *this);
    if (readings_) {
      sample_.sensors = *readings_;
      sample_.x_est = *estimate_;
      sample_.estimated = true;
    }
  } catch (const std::exception& e) {
    Fail(RunStatus::kControllerFailed, e.what());
    return false;
  }
  return true;
}

bool Simulator::Allocated(const Allocation& a, const Wrench& u) {
  sample_.u = u;
  allocation_ = a;
  sample_.motor_cmd = a.motor_cmd;
  sample_.saturated = a.saturated;
  // A NaN command would pass the saturation (clamp keeps NaN) into CVODE and end the run as an
  // integrator failure one period later, with NaN commands in the log: stop at the step that
  // produced it, before it is logged or held.
  if (!Finite(a, u)) {
    const Sample& s = sample_;
    End(RunStatus::kControllerFailed,
        fmt::format("t = {:.4f} s: non-finite controller output (thrust {} N, torque ({}, {}, {}) N·m, "
                    "motor commands ({}, {}, {}, {}))", s.t, s.u.thrust, s.u.tau_B.x(), s.u.tau_B.y(),
                    s.u.tau_B.z(), s.motor_cmd[0], s.motor_cmd[1], s.motor_cmd[2], s.motor_cmd[3]));
    return false;
  }
  return true;
}

namespace {

Actuation Motors(const Allocator& allocator, const Vector4d& motor_cmd) {
  Actuation a;
  a.allocation.motor_cmd = allocator.Clamp(motor_cmd);
  a.allocation.saturated = allocator.Saturated(motor_cmd);
  // The wrench the flight software's mixer believes the clamped commands make.
  a.u = allocator.mixer().WrenchFromThrusts(allocator.mixer().ThrustsFromCommands(a.allocation.motor_cmd));
  return a;
}

}  // namespace

Actuation Actuate(const Allocator& allocator, InnerLoops& loops, const Command& c, const State& estimate) {
  switch (c.level) {
    case CommandLevel::kMotors: return Motors(allocator, c.u);
    case CommandLevel::kRotorSpeeds: return Motors(allocator, allocator.CommandForRotorSpeed(c.u));
    case CommandLevel::kWrench: {
      const Wrench u{c.u[0], c.u.tail<3>()};
      return {allocator.Allocate(u), u};
    }
    default: {
      const Wrench u = loops.ToWrench(c, estimate);
      return {allocator.Allocate(u), u};
    }
  }
}

bool Simulator::ApplyWrench(const Wrench& u) { return Allocated(allocator_.Allocate(u), u); }

bool Simulator::Apply(const Command& c) {
  const Actuation a = Actuate(allocator_, inner_loops_, c, *estimate_);
  return Allocated(a.allocation, a.u);
}

bool Simulator::ApplyMotors(const Vector4d& motor_cmd) {
  const Actuation a = Motors(allocator_, motor_cmd);
  return Allocated(a.allocation, a.u);
}

bool Simulator::Advance() {
  MAMBOSIM_CHECK(!done_, "Simulator::Advance: the run has ended (Reset starts another)");
  const Sample& s = sample_;
  const double t = s.t;
  Emit(s);
  result_.end_time = t;
  if (k_ == n_steps_) {
    if (const auto end = monitor_->AtEnd()) {
      End(end->status, end->message);
    } else {
      End(RunStatus::kCompleted, "");
    }
    return false;
  }

  held_cmd_ = s.motor_cmd;
  if (!pending_cmds_.empty()) {
    pending_cmds_.push_back(held_cmd_);
    held_cmd_ = pending_cmds_.front();
    pending_cmds_.pop_front();
  }
  const double t_next = static_cast<double>(k_ + 1) * options_.ts;
  bool modified = false;
  const double q_norm = y_.segment<4>(layout::kQ).norm();
  if (options_.integration.cvode.restart == CvodeRestart::kReinit || std::abs(q_norm - 1.0) > options_.integration.quaternion_tolerance) {
    y_.segment<4>(layout::kQ) /= q_norm;
    modified = options_.integration.cvode.restart != CvodeRestart::kReinit;  // kReinit restarts anyway
  }
  const CvodeOutcome outcome = integrator_->Advance(t_next, y_, modified);
  if (!outcome.ok) {
    End(RunStatus::kIntegratorFailed, fmt::format("CVODE failed in [{:.4f}, {:.4f}] s: {}", t, t_next, outcome.message));
    return false;
  }
  x_ = UnpackState(y_.data(), with_rotors_);
  x_.q_IB.normalize();
  if (const auto end = monitor_->Check(x_, t_next)) {
    // Log the offending state so the CSV shows where the run ended. No command is computed for
    // it: the held command of the last period is shown.
    Sample last = s;
    last.t = t_next;
    last.x = x_;
    const FlatReference& r_next = ReferenceAt(k_ + 1);
    last.ref = r_next.flat;
    if (wind_) last.wind_I = wind_->VelocityAt(t_next, x_.p_I);
    try {
      last.q_ref = ReferenceAttitude(r_next);
    } catch (const std::exception&) {
      // keep the previous q_ref: the reference has no attitude at t_next
    }
    Emit(last);
    result_.end_time = t_next;
    End(end->status, fmt::format("t = {:.4f} s: {}", t_next, end->message));
    return false;
  }
  ++k_;
  return true;
}

const SimResult& Simulator::result() {
  result_.cvode = integrator_->stats();
  return result_;
}

SimResult Simulator::TakeResult() {
  result_.cvode = integrator_->stats();
  return std::move(result_);
}

}  // namespace mambosim
