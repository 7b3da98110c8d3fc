#include <mambosim/sim/vec_simulator.h>

#include <algorithm>

namespace mambosim {

namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Below this many vehicles per thread a step runs on the caller's thread alone: waking the
// workers costs more than it saves.
constexpr std::size_t kMinPerThread = 8;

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
  r.sensor.seed = SplitMix64(seed);
  r.sensors.seed = SplitMix64(seed + 1);
  if (r.wind && r.wind->dryden) r.wind->dryden->seed = SplitMix64(seed + 2);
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

void StepPool::Run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& task) {
  const std::size_t parts = std::min<std::size_t>(static_cast<std::size_t>(threads()), std::max<std::size_t>(1, n / kMinPerThread));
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

VecSimulator::VecSimulator(std::size_t n, const std::function<std::unique_ptr<Simulator>(std::size_t)>& make,
                           const State& x0, CommandLevel level, int threads)
    : x0_(x0), level_(level), pool_(threads) {
  sims_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) sims_.push_back(make(i));
}

void VecSimulator::Reset(double* obs) {
  pool_.Run(sims_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Simulator& s = *sims_[i];
      if (s.Reset(x0_)) s.Observe();
      WriteObservation(s, obs + i * kObservationSize);
    }
  });
}

void VecSimulator::Step(const double* actions, double* obs, double* reward, bool* terminated, bool* truncated) {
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
  for (std::size_t i = 0; i < sims_.size(); ++i) WriteState(sims_[i]->state(), out + i * kStateSize);
}

}  // namespace mambosim
