#include <mambosim/sense/truth.h>

#include <algorithm>

#include <mambosim/math/so3.h>

namespace mambosim {

void VisitTruthPathParams(Archive& a, TruthPathParams& o) {
  a.Integer("delay_steps", o.delay_steps, 0, 1000, false,
            {"", "control periods the true state reaches the controller late"});
  a.Number("position_noise", o.position_noise, kNonNegative, false, {"m", "1σ white noise on the position"});
  a.Number("velocity_noise", o.velocity_noise, kNonNegative, false, {"m/s", "1σ white noise on the velocity"});
  a.Number("attitude_noise", o.attitude_noise, kNonNegative, false, {"rad", "1σ white noise on the attitude"});
  a.Number("rate_noise", o.rate_noise, kNonNegative, false, {"rad/s", "1σ white noise on the body rates"});
  a.UInt64("seed", o.seed, false, {"", "seed of the noise"});
}

TruthEstimator::TruthEstimator(const TruthPathParams& o)
    : o_(o),
      noisy_(o.position_noise > 0 || o.velocity_noise > 0 || o.attitude_noise > 0 || o.rate_noise > 0),
      noise_(o.seed),
      history_(static_cast<std::size_t>(std::max(o.delay_steps, 0)) + 1) {}

void TruthEstimator::Reset(const State& /*x0*/) {
  noise_ = NormalRandom(o_.seed);
  pushed_ = 0;
}

const State& TruthEstimator::Estimate(long /*k*/, const State& truth, PlantProbe& /*plant*/) {
  const bool noisy = noisy_;
  // No delay, no noise: the controller sees the truth itself (no copy).
  if (history_.size() == 1 && !noisy) return truth;
  // The measurement is the oldest of the last delay_steps + 1 true states (no allocation per
  // step), the first state until the line has filled.
  const std::size_t n = history_.size();
  history_[pushed_ % n] = truth;
  ++pushed_;
  const State& oldest = history_[pushed_ <= n ? 0 : pushed_ % n];
  if (!noisy) return oldest;
  State& m = measured_;
  m = oldest;
  if (o_.position_noise > 0) m.p_I += o_.position_noise * noise_.Normal3();
  if (o_.velocity_noise > 0) m.v_I += o_.velocity_noise * noise_.Normal3();
  if (o_.attitude_noise > 0) m.q_IB = Plus(m.q_IB, o_.attitude_noise * noise_.Normal3());
  if (o_.rate_noise > 0) m.w_B += o_.rate_noise * noise_.Normal3();
  return m;
}

}  // namespace mambosim
