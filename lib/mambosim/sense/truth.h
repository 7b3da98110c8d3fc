#pragma once
/// What a controller sees at each control instant (docs/design.md §3, §11): the Estimator
/// interface the engine calls once per period, and its truth implementation — the true state,
/// optionally delayed by whole control periods and with white Gaussian noise. The onboard
/// implementation (sensors and the flight software's estimator) is OnboardEstimator in
/// estimator.h.

#include <cstdint>
#include <memory>
#include <vector>

#include <mambosim/math/random.h>
#include <mambosim/model/vehicle.h>
#include <mambosim/schema/archive.h>
#include <mambosim/sense/sensors.h>

namespace mambosim {

/// The plant at the current control instant, for an estimator whose sensors need more than the
/// state (an accelerometer feels the acceleration).
class PlantProbe {
 public:
  virtual ~PlantProbe() = default;
  /// The plant's acceleration a_I at t_k, under the command held over the last period.
  virtual Vector3d AccelerationAt(long k) = 0;
};

/// Turns the true state at each control instant into the state the controller sees.
class Estimator {
 public:
  virtual ~Estimator() = default;
  /// Start from the true initial state.
  virtual void Reset(const State& x0) = 0;
  /// The state the controller sees at t_k = k·ts, from the true state there. Called once per
  /// control instant, k = 0, 1, ...; the reference is valid until the next call.
  virtual const State& Estimate(long k, const State& truth, PlantProbe& plant) = 0;
  /// The sensor readings the last estimate was made from; nullptr when it reads no sensors (the
  /// time series then has no estimation columns).
  virtual const SensorReadings* readings() const { return nullptr; }
};

/// The truth path's options: the true state, delayed and with white Gaussian noise (seeded; the
/// same seed gives the same run).
struct TruthPathParams {
  int delay_steps = 0;           // control periods (Simulink's model has one)
  double position_noise = 0.0;   // m, 1σ per axis
  double velocity_noise = 0.0;   // m/s
  double attitude_noise = 0.0;   // rad, 1σ of a body-frame rotation vector
  double rate_noise = 0.0;       // rad/s
  std::uint64_t seed = 1;
};

/// TruthPathParams' keys (the scenario's `sensor` section), once.
void VisitTruthPathParams(Archive& a, TruthPathParams& o);

/// The true state through a delay line, plus seeded Gaussian noise.
class TruthEstimator final : public Estimator {
 public:
  explicit TruthEstimator(const TruthPathParams& options);
  void Reset(const State& x0) override;
  const State& Estimate(long k, const State& truth, PlantProbe& plant) override;

 private:
  TruthPathParams o_;
  bool noisy_;                  // some noise is on
  State measured_;
  NormalRandom noise_;
  std::vector<State> history_;  // the last delay_steps + 1 true states, a ring
  std::size_t pushed_ = 0;      // states measured so far
};

}  // namespace mambosim
