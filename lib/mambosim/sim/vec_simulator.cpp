#include <mambosim/sim/vec_simulator.h>

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include <mambosim/model/batch_plant.h>

namespace mambosim {

namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Below this many vehicles per thread, waking a worker costs more than the batched steps it
// takes over (docs/design.md §14).
constexpr std::size_t kBatchMinPerThread = 256;

template <class V>
void Put(double* o, const V& v) {
  for (int i = 0; i < v.size(); ++i) o[i] = v[i];
}

}  // namespace

void WriteState(const State& x, double* o) {
  Put(o, x.p_I);
  Put(o + 3, x.v_I);
  o[6] = x.q_IB.w(), o[7] = x.q_IB.x(), o[8] = x.q_IB.y(), o[9] = x.q_IB.z();
  Put(o + 10, x.w_B);
  Put(o + 13, x.rotor_speed);
}

void WriteObservation(const Simulator& sim, double* o) {
  const State& e = sim.estimate();
  Put(o, e.p_I);
  Put(o + 3, e.v_I);
  o[6] = e.q_IB.w(), o[7] = e.q_IB.x(), o[8] = e.q_IB.y(), o[9] = e.q_IB.z();
  Put(o + 10, e.w_B);
  const FlatOutput& r = sim.sample().ref;
  Put(o + 13, r.p_I);
  Put(o + 16, r.v_I);
  Put(o + 19, r.a_I);
  o[22] = r.yaw;
}

SimOptions Reseeded(const SimOptions& o, std::uint64_t seed) {
  SimOptions r = o;
  r.sensing.truth.seed = SplitMix64(seed);
  r.sensing.suite.seed = SplitMix64(seed + 1);
  if (r.environment.wind && r.environment.wind->dryden) r.environment.wind->dryden->seed = SplitMix64(seed + 2);
  return r;
}

StepPool::StepPool(int threads) {
  const int n = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 1; i < n; ++i) workers_.emplace_back([this, i] { Work(static_cast<std::size_t>(i)); });
}

StepPool::~StepPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void StepPool::Run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& task,
                   std::size_t min_per_thread) {
  // Below min_per_thread vehicles per thread a step runs on the caller's thread alone: waking
  // the workers costs more than it saves.
  const std::size_t parts = std::min<std::size_t>(static_cast<std::size_t>(threads()), std::max<std::size_t>(1, n / min_per_thread));
  if (parts <= 1) {
    task(0, n);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    n_ = n;
    pending_ = workers_.size();
    ++generation_;
  }
  start_.notify_all();
  // The caller takes chunk 0; worker i chunk i (chunks of equal size, the vehicles cost alike).
  const std::size_t per = (n + threads() - 1) / static_cast<std::size_t>(threads());
  task(0, std::min(n, per));
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  task_ = nullptr;
}

void StepPool::Work(std::size_t id) {
  std::size_t seen = 0;
  for (;;) {
    const std::function<void(std::size_t, std::size_t)>* task;
    std::size_t n;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      task = task_;
      n = n_;
    }
    const std::size_t per = (n + static_cast<std::size_t>(threads()) - 1) / static_cast<std::size_t>(threads());
    const std::size_t begin = std::min(n, id * per), end = std::min(n, begin + per);
    if (begin < end) (*task)(begin, end);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

const char* ToString(VecIntegrator integrator) { return integrator == VecIntegrator::kRk4 ? "rk4" : "cvode"; }

std::optional<VecIntegrator> ParseVecIntegrator(std::string_view name) {
  if (name == "cvode") return VecIntegrator::kCvode;
  if (name == "rk4") return VecIntegrator::kRk4;
  return std::nullopt;
}

std::string BatchUnsupported(const VehicleParams& plant, const SimOptions& o) {
  std::vector<std::string> what;
  if (o.sensing.estimator.type != EstimatorType::kTruth) what.emplace_back("an onboard estimator (estimator.type)");
  const TruthPathParams& s = o.sensing.truth;
  if (s.delay_steps != 0 || s.position_noise != 0.0 || s.velocity_noise != 0.0 || s.attitude_noise != 0.0 ||
      s.rate_noise != 0.0)
    what.emplace_back("sensor noise or delay (sensor)");
  if (o.environment.wind) what.emplace_back("a wind field (wind)");
  if (o.effects.aerodynamics) what.emplace_back("rotor aerodynamics (aerodynamics)");
  if (o.environment.ground) what.emplace_back("ground contact (ground)");
  const Matrix3d& J = plant.inertia;
  if (J(0, 1) != 0.0 || J(0, 2) != 0.0 || J(1, 2) != 0.0 || J(1, 0) != 0.0 || J(2, 0) != 0.0 || J(2, 1) != 0.0)
    what.emplace_back("a non-diagonal inertia");
  std::string out;
  for (const std::string& w : what) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// The batched path: every vehicle's plant in one BatchPlant, the rest of each vehicle's step as
// Simulator's (Actuate, the delay line, the bounds, the reference at t_k), with the controller
// seeing the true state. All running vehicles are at the same instant k (they start together at
// Reset); a vehicle that ended keeps its last state and the reference it last observed.
struct VecSimulator::Batch {
  // The reference at t_k, and why its attitude cannot be had ("" if it can): what Observe
  // asks of it (Simulator::ReferenceAttitude).
  struct Instant {
    FlatOutput flat;
    std::string failure;
  };

  Batch(std::size_t n, const VehicleParams& plant_in, const VehicleParams& model, const Reference& ref_in,
        const SimOptions& options, CommandLevel level_in, int substeps_in)
      : plant(plant_in),
        ref(ref_in),
        o(options),
        level(level_in),
        substeps(substeps_in),
        n_steps(static_cast<long>(std::llround(options.duration / options.ts))),
        allocator(model, plant_in),
        dist{options.effects.disturbance.force_I, options.effects.disturbance.torque_B, options.effects.disturbance.wind_I,
             options.effects.disturbance.drag_coefficient},
        bp(plant_in, dist, n),
        no_loops(InnerLoopGains(options), model),
        done(n, 1),
        active(n, 0),
        status(n, RunStatus::kCompleted),
        ref_k(n, 0),
        delay(static_cast<std::size_t>(options.effects.actuator.delay_steps) * 4 * n, 0.0) {
    if (level > CommandLevel::kWrench) loops.assign(n, InnerLoops(InnerLoopGains(options), model));
  }

  const Instant& At(long step) {
    while (static_cast<long>(instants.size()) <= step) {
      const double t = static_cast<double>(instants.size()) * o.ts;
      const FlatReference r = EvaluateFlatReference(ref, t, plant.gravity, o.reference_attitude);
      Instant in{r.flat, ""};
      try {
        if (!r.unit_state) FlatToState(r.flat, plant.mass, plant.gravity, o.reference_attitude);
      } catch (const std::exception& e) {
        in.failure = e.what();
      }
      instants.push_back(std::move(in));
    }
    return instants[static_cast<std::size_t>(step)];
  }

  void End(std::size_t i, RunStatus s) {
    done[i] = 1;
    status[i] = s;
  }

  void Write(std::size_t i, double* obs, double* reward, bool* terminated, bool* truncated) const {
    const State x = bp.Get(i);
    const FlatOutput& r = instants[static_cast<std::size_t>(ref_k[i])].flat;
    double* o_i = obs + i * kObservationSize;
    // The estimate is the true state (estimator truth, no noise or delay), q normalised.
    Put(o_i, x.p_I);
    Put(o_i + 3, x.v_I);
    o_i[6] = x.q_IB.w(), o_i[7] = x.q_IB.x(), o_i[8] = x.q_IB.y(), o_i[9] = x.q_IB.z();
    Put(o_i + 10, x.w_B);
    Put(o_i + 13, r.p_I);
    Put(o_i + 16, r.v_I);
    Put(o_i + 19, r.a_I);
    o_i[22] = r.yaw;
    if (reward) reward[i] = -(x.p_I - r.p_I).norm();
    if (terminated) {
      const bool to_end = done[i] && RanToEnd(status[i]);
      terminated[i] = done[i] && !to_end;
      truncated[i] = to_end;
    }
  }

  void Reset(StepPool& pool, const State& x0, double* obs) {
    k = 0;
    head = 0;
    const Instant& first = At(0);
    TerminationMonitor monitor(o.termination, nullptr);
    const std::optional<RunEnd> end = monitor.Check(x0, 0.0);
    // Until the first command arrives the delay line holds the command of the initial rotor
    // speeds (Simulator::Reset).
    const Vector4d c0 = allocator.Clamp(allocator.CommandForRotorSpeed(x0.rotor_speed));
    const std::size_t per_vehicle_delay = delay.size() / std::max<std::size_t>(1, bp.size());
    pool.Run(bp.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        bp.Set(i, x0);
        bp.Hold(i, Vector4d::Zero());
        done[i] = 0;
        status[i] = RunStatus::kCompleted;
        ref_k[i] = 0;
        if (!loops.empty()) loops[i].Reset();
        for (std::size_t d = 0; d < per_vehicle_delay; d += 4) Eigen::Map<Vector4d>(delay.data() + i * per_vehicle_delay + d) = c0;
        if (end) End(i, end->status);
        else if (!first.failure.empty()) End(i, RunStatus::kControllerFailed);
        Write(i, obs, nullptr, nullptr, nullptr);
      }
    }, kBatchMinPerThread);
  }

  void Step(StepPool& pool, const double* actions, double* obs, double* reward, bool* terminated, bool* truncated) {
    const Instant* next = k < n_steps ? &At(k + 1) : nullptr;
    const double t_next = static_cast<double>(k + 1) * o.ts;
    const std::size_t per_vehicle_delay = delay.size() / std::max<std::size_t>(1, bp.size());
    pool.Run(bp.size(), [&](std::size_t b, std::size_t e) {
      TerminationMonitor monitor(o.termination, nullptr);  // without ground contact: the bounds alone
      for (std::size_t i = b; i < e; ++i) {
        active[i] = 0;
        if (done[i]) continue;
        const State x = bp.Get(i);
        const Command c{level, Eigen::Map<const Vector4d>(actions + 4 * i)};
        const Actuation a = Actuate(allocator, loops.empty() ? no_loops : loops[i], c, x);
        if (!Finite(a.allocation, a.u)) {
          End(i, RunStatus::kControllerFailed);
          continue;
        }
        if (!next) {
          End(i, RunStatus::kCompleted);
          continue;
        }
        Vector4d held = a.allocation.motor_cmd;
        if (per_vehicle_delay) {
          // The delay line: hold the command of delay_steps periods ago, keep this one.
          Eigen::Map<Vector4d> slot(delay.data() + i * per_vehicle_delay + 4 * head);
          const Vector4d oldest = slot;
          slot = held;
          held = oldest;
        }
        bp.Hold(i, held);
        active[i] = 1;
      }
      bp.Advance(b, e, o.ts, substeps, active.data());
      for (std::size_t i = b; i < e; ++i) {
        if (active[i]) {
          bp.Normalise(i);
          if (const auto end = monitor.Check(bp.Get(i), t_next)) {
            End(i, end->status);
          } else {
            ref_k[i] = k + 1;
            if (!next->failure.empty()) End(i, RunStatus::kControllerFailed);
          }
        }
        Write(i, obs, reward, terminated, truncated);
      }
    }, kBatchMinPerThread);
    if (next) {
      ++k;
      if (per_vehicle_delay) head = (head + 1) % (per_vehicle_delay / 4);
    }
  }

  VehicleParams plant;
  const Reference& ref;
  SimOptions o;
  CommandLevel level;
  int substeps;
  long n_steps;
  Allocator allocator;
  BatchLoads dist;
  BatchPlant bp;
  InnerLoops no_loops;             // never stepped: the levels up to the wrench need no loops
  std::vector<InnerLoops> loops;   // vehicle i's, for the levels above the wrench
  std::vector<unsigned char> done, active;
  std::vector<RunStatus> status;
  std::vector<long> ref_k;         // the instant of the reference vehicle i observed last
  std::vector<Instant> instants;   // t_0, t_1, ... as far as flown
  std::vector<double> delay;       // vehicle i's delay line: delay_steps commands, a ring at `head`
  std::size_t head = 0;
  long k = 0;
};

VecSimulator::VecSimulator(std::size_t n, const std::function<std::unique_ptr<Simulator>(std::size_t)>& make,
                           const State& x0, CommandLevel level, int threads)
    : n_(n), x0_(x0), level_(level), pool_(threads) {
  sims_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) sims_.push_back(make(i));
}

VecSimulator::VecSimulator(std::size_t n, const VehicleParams& plant, const VehicleParams& model, const Reference& ref,
                           const SimOptions& options, std::uint64_t seed, const State& x0, CommandLevel level,
                           const VecOptions& vo)
    : n_(n), x0_(x0), level_(level), pool_(vo.threads) {
  if (vo.integrator == VecIntegrator::kCvode) {
    sims_.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      sims_.push_back(std::make_unique<Simulator>(plant, model, ref, Reseeded(options, seed + i), SampleOutput{false, {}}));
    return;
  }
  if (vo.substeps < 1 || vo.substeps > 1000)
    throw std::invalid_argument(fmt::format("substeps: expected an integer in [1, 1000], got {}", vo.substeps));
  if (const std::string no = BatchUnsupported(plant, options); !no.empty())
    throw std::invalid_argument("integrator rk4 (the batched nominal plant) cannot fly " + no +
                                "; use integrator cvode, or switch these off");
  batch_ = std::make_unique<Batch>(n, plant, model, ref, options, level, vo.substeps);
}

VecSimulator::~VecSimulator() = default;

Simulator& VecSimulator::at(std::size_t i) {
  if (batch_) throw std::logic_error("VecSimulator::at: the rk4 integrator has no per-vehicle Simulator");
  return *sims_[i];
}

RunStatus VecSimulator::status(std::size_t i) {
  if (batch_) return batch_->status[i];
  return sims_[i]->done() ? sims_[i]->result().status : RunStatus::kCompleted;
}

void VecSimulator::Reset(double* obs) {
  if (batch_) return batch_->Reset(pool_, x0_, obs);
  pool_.Run(sims_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Simulator& s = *sims_[i];
      if (s.Reset(x0_)) s.Observe();
      WriteObservation(s, obs + i * kObservationSize);
    }
  });
}

void VecSimulator::Step(const double* actions, double* obs, double* reward, bool* terminated, bool* truncated) {
  if (batch_) return batch_->Step(pool_, actions, obs, reward, terminated, truncated);
  pool_.Run(sims_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Simulator& s = *sims_[i];
      if (!s.done()) {
        const Command c{level_, Eigen::Map<const Vector4d>(actions + 4 * i)};
        if (s.Apply(c) && s.Advance()) s.Observe();
      }
      WriteObservation(s, obs + i * kObservationSize);
      reward[i] = -(s.state().p_I - s.sample().ref.p_I).norm();
      const bool ended = s.done();
      const bool to_end = ended && RanToEnd(s.result().status);
      terminated[i] = ended && !to_end;
      truncated[i] = to_end;
    }
  });
}

void VecSimulator::States(double* out) const {
  if (batch_) {
    for (std::size_t i = 0; i < n_; ++i) WriteState(batch_->bp.Get(i), out + i * kStateSize);
    return;
  }
  for (std::size_t i = 0; i < sims_.size(); ++i) WriteState(sims_[i]->state(), out + i * kStateSize);
}

}  // namespace mambosim
