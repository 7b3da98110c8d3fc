#pragma once
/// Stepping many vehicles at once (docs/design.md §3.2): n Simulators of one configuration,
/// each with its own seed, stepped together at the control rate on worker threads, with plain
/// arrays in and out (the Python VecSimulator's numpy buffers).

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <mambosim/sim/simulator.h>

namespace mambosim {

/// What a stepping caller observes at t_k: the estimate p_I v_I q_IB(w x y z) w_B (13), then the
/// reference p_I v_I a_I yaw (10).
inline constexpr int kObservationSize = 23;
/// The true state: p_I v_I q_IB(w x y z) w_B rotor_speed (17).
inline constexpr int kStateSize = 17;
void WriteObservation(const Simulator& sim, double* out);
void WriteState(const State& x, double* out);

/// `o` with every noise source seeded from `seed` (the truth path's noise, the sensor suite,
/// the Dryden turbulence), each its own stream (SplitMix64 of seed and the source's index).
SimOptions Reseeded(const SimOptions& o, std::uint64_t seed);

/// Runs task(begin, end) over [0, n) in chunks on persistent worker threads (the caller's thread
/// is one of them); inline when there is one thread or little work.
class StepPool {
 public:
  explicit StepPool(int threads);
  ~StepPool();
  StepPool(const StepPool&) = delete;
  StepPool& operator=(const StepPool&) = delete;
  /// Below `min_per_thread` vehicles a thread, fewer threads (one: the caller's, inline).
  void Run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& task, std::size_t min_per_thread = 8);
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void Work(std::size_t id);
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(std::size_t, std::size_t)>* task_ = nullptr;
  std::size_t n_ = 0, generation_ = 0, pending_ = 0;
  bool stop_ = false;
};

/// How VecSimulator integrates its vehicles' plants (docs/stepping.md, "Two integrators").
enum class VecIntegrator {
  kCvode,  // each vehicle its own Simulator: CVODE at the scenario's tolerances, every scenario (the default)
  kRk4,    // all vehicles in one BatchPlant (model/batch_plant.h): classical RK4, a fixed number of
           // steps per control period; the nominal plant only (BatchUnsupported says what is not)
};
const char* ToString(VecIntegrator integrator);
std::optional<VecIntegrator> ParseVecIntegrator(std::string_view name);

/// RK4 steps per 5 ms control period by default: 1 (h = 5 ms = τ_m/3 on the Mambo). Its position
/// error over 10 s is below CVODE's own at the shipped tolerances (docs/stepping.md's table).
inline constexpr int kDefaultRk4Substeps = 1;

struct VecOptions {
  VecIntegrator integrator = VecIntegrator::kCvode;
  int substeps = kDefaultRk4Substeps;  // kRk4: RK4 steps per control period, ≥ 1
  int threads = 0;                     // 0 = all cores
};

/// What in `options` (or the plant) the batched RK4 path does not fly, "" if it flies all of it:
/// it flies the rigid body, the motor lag (or the static map), gravity, the constant force,
/// torque and linear drag of `disturbance`, the actuation delay and the state bounds, with the
/// controller seeing the true state (estimator truth without sensor noise or delay).
std::string BatchUnsupported(const VehicleParams& plant, const SimOptions& options);

/// n vehicles flying one configuration at one command level. After Reset every vehicle is at
/// t = 0; Step applies one command each and advances every running vehicle one control period.
class VecSimulator {
 public:
  /// `make(i)`: vehicle i's Simulator; `x0`: the initial state; `threads`: 0 = all cores.
  VecSimulator(std::size_t n, const std::function<std::unique_ptr<Simulator>(std::size_t)>& make, const State& x0,
               CommandLevel level, int threads = 0);
  /// n vehicles of `plant` flown with the mixing of `model` along `ref` (which must outlive this),
  /// vehicle i seeded with seed + i (Reseeded), integrated as `vo` says. kRk4 throws
  /// std::invalid_argument naming what BatchUnsupported finds, or a bad substep count.
  VecSimulator(std::size_t n, const VehicleParams& plant, const VehicleParams& model, const Reference& ref,
               const SimOptions& options, std::uint64_t seed, const State& x0, CommandLevel level,
               const VecOptions& vo = {});
  ~VecSimulator();
  std::size_t size() const { return n_; }
  VecIntegrator integrator() const { return batch_ ? VecIntegrator::kRk4 : VecIntegrator::kCvode; }
  /// Every vehicle back to t = 0; `obs`: n × kObservationSize.
  void Reset(double* obs);
  /// One period: `actions` n × 4 (the level's numbers); fills `obs` (n × kObservationSize),
  /// `reward` (−|p − p_ref|, m, of the true position at the new instant), `terminated` (the run
  /// ended early: crashed, diverged, failed) and `truncated` (it went its full duration). A
  /// vehicle already ended is left as it is (its flags stay set) until Reset.
  void Step(const double* actions, double* obs, double* reward, bool* terminated, bool* truncated);
  /// The true states, n × kStateSize.
  void States(double* out) const;
  /// How vehicle i's run stands: kCompleted while it runs or when it flew its full duration.
  RunStatus status(std::size_t i);
  /// Vehicle i's Simulator (kCvode only).
  Simulator& at(std::size_t i);

 private:
  struct Batch;
  std::size_t n_;
  std::vector<std::unique_ptr<Simulator>> sims_;
  std::unique_ptr<Batch> batch_;
  State x0_;
  CommandLevel level_;
  StepPool pool_;
};

}  // namespace mambosim
