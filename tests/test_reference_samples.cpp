// The work a sweep shares between its runs, and the shortcuts of the control step, change no
// result: the reference's flat state computed once (by the engine, or once per sweep in
// ReferenceSamples) is FlatToState's to the bit, the heading alone is EulerZyxFromQuaternion's yaw,
// a run flown with shared samples logs the same doubles as one without, and the sensor's delay line
// delivers exactly the true state of n periods before (docs/design.md §3, §5.2).
#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include <mambosim/sim/engine.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
using testing::LoadShipped;
using testing::SourcePath;

// Bit-for-bit equality of doubles (NaN payloads and the sign of zero included).
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Derived>
bool SameBits(const Eigen::MatrixBase<Derived>& a, const Eigen::MatrixBase<Derived>& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!SameBits(a.derived().data()[i], b.derived().data()[i])) return false;
  return true;
}

bool SameBits(const FlatState& a, const FlatState& b) {
  return SameBits(a.p_I, b.p_I) && SameBits(a.v_I, b.v_I) && SameBits(a.v_B, b.v_B) &&
         SameBits(a.q_IB.coeffs(), b.q_IB.coeffs()) && SameBits(a.w_B, b.w_B) && SameBits(a.thrust, b.thrust);
}

bool SameBits(const Sample& a, const Sample& b) {
  return SameBits(a.t, b.t) && SameBits(a.x.p_I, b.x.p_I) && SameBits(a.x.v_I, b.x.v_I) &&
         SameBits(a.x.q_IB.coeffs(), b.x.q_IB.coeffs()) && SameBits(a.x.w_B, b.x.w_B) &&
         SameBits(a.x.rotor_speed, b.x.rotor_speed) && SameBits(a.ref.p_I, b.ref.p_I) && SameBits(a.ref.v_I, b.ref.v_I) &&
         SameBits(a.ref.a_I, b.ref.a_I) && SameBits(a.ref.j_I, b.ref.j_I) && SameBits(a.ref.yaw, b.ref.yaw) &&
         SameBits(a.q_ref.coeffs(), b.q_ref.coeffs()) && SameBits(a.motor_cmd, b.motor_cmd) &&
         SameBits(a.u.thrust, b.u.thrust) && SameBits(a.u.tau_B, b.u.tau_B) && a.saturated == b.saturated;
}

// GIVEN random attitudes, also unnormalised and near the ZYX singularity
// THEN YawFromQuaternion is the yaw EulerZyxFromQuaternion returns, to the bit.
TEST(ReferenceShortcuts, YawAloneIsTheEulerYaw) {
  std::mt19937_64 rng(14);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    if (i % 4 == 1) q = Quaterniond(Eigen::AngleAxisd(M_PI / 2 - 1e-9 * n(rng), Vector3d::UnitY())) * q;
    if (i % 4 == 2) q.coeffs() *= 3.7;  // both normalise first
    ASSERT_TRUE(SameBits(YawFromQuaternion(q), EulerZyxFromQuaternion(q).z())) << i;
  }
}

// GIVEN the flat outputs of every shipped reference kind at many instants, both attitude modes
// WHEN the unit-mass flat state is scaled to a mass
// THEN it is FlatToState at that mass, to the bit (mass enters only as m·‖g e3 − a‖).
TEST(ReferenceShortcuts, UnitMassFlatStateScaledIsFlatToState) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> mass(0.01, 1.0), gravity(9.7, 9.9);
  for (const char* name : {"paper_lemniscate", "lemniscate_aggressive", "circle_yaw", "waypoints_minsnap", "step_x"}) {
    const ScenarioConfig c = LoadShipped(name);
    const auto ref = BuildScenarioReference(c);
    for (const AttitudeMode mode : {AttitudeMode::kHeading, AttitudeMode::kMinimumTilt}) {
      for (int k = 0; k <= 400; ++k) {
        const double t = k * c.sim.duration / 400, m = mass(rng), g = gravity(rng);
        const FlatReference r = EvaluateFlatReference(*ref, t, g, mode);
        ASSERT_TRUE(r.unit_state.has_value()) << name << " t = " << t;
        EXPECT_TRUE(SameBits(r.ForMass(m), FlatToState(ref->Evaluate(t), m, g, mode))) << name << " t = " << t;
      }
    }
  }
}

TEST(ReferenceShortcuts, NoAttitudeLeavesTheUnitStateEmpty) {
  // Free fall (a = g e3) has no thrust direction: FlatToState throws, the sample has no state.
  const HoverReference hover(Vector3d(0, 0, -1), 0.0);
  struct FreeFall final : Reference {
    FlatOutput Evaluate(double) const override {
      FlatOutput f;
      f.a_I = Vector3d(0, 0, 9.81);
      return f;
    }
    std::string Name() const override { return "free_fall"; }
  } fall;
  EXPECT_TRUE(EvaluateFlatReference(hover, 0.0, 9.81, AttitudeMode::kHeading).unit_state.has_value());
  EXPECT_FALSE(EvaluateFlatReference(fall, 0.0, 9.81, AttitudeMode::kHeading).unit_state.has_value());
  EXPECT_THROW(FlatToState(fall.Evaluate(0.0), 0.063, 9.81), FlatnessError);
}

// Flies c with and without the reference's shared samples and compares the logs bit for bit.
void ExpectSameFlight(const ScenarioConfig& c) {
  const auto ref = BuildScenarioReference(c);
  const VehicleParams plant = BuildPlant(c);
  const long n = std::llround(c.sim.duration / c.sim.ts);
  const ReferenceSamples samples(*ref, c.sim.ts, n, plant.gravity, c.sim.reference_attitude);
  ASSERT_TRUE(samples.Covers(c.sim.ts, n, plant.gravity, c.sim.reference_attitude));
  const RunResult alone = RunScenario(c);
  const RunResult shared = RunScenario(c, {}, &samples);
  ASSERT_EQ(alone.sim.log.size(), shared.sim.log.size());
  EXPECT_EQ(alone.report.status, shared.report.status);
  EXPECT_EQ(alone.report.message, shared.report.message);
  EXPECT_EQ(alone.sim.cvode.steps, shared.sim.cvode.steps);
  for (std::size_t i = 0; i < alone.sim.log.size(); ++i)
    ASSERT_TRUE(SameBits(alone.sim.log[i], shared.sim.log[i])) << c.name << " " << c.controller.name << " sample " << i;
}

TEST(ReferenceSamples, RunsFlyTheSameWithAndWithoutThem) {
  for (const char* controller : {"pid", "tgelqr", "tgelqr_integral"}) {
    ExpectSameFlight(LoadShipped("paper_lemniscate", controller, {"duration=5"}));
    ExpectSameFlight(LoadShipped("circle_yaw", controller, {"duration=5"}));
  }
  // The minimum-tilt attitude in both the controller and the log, and a heavier plant than model.
  ExpectSameFlight(LoadShipped("lemniscate_aggressive", "tgelqr",
                               {"duration=5", "controller.attitude.reference=minimum_tilt", "reference_attitude=minimum_tilt",
                                "plant_mismatch.mass=1.1"}));
  // Log and controller in different modes: the controller makes its own flat state.
  ExpectSameFlight(LoadShipped("paper_lemniscate", "tgelqr", {"duration=5", "reference_attitude=minimum_tilt"}));
  // A run that ends early logs its last state's reference from the samples too.
  ExpectSameFlight(LoadShipped("paper_lemniscate", "tgelqr", {"duration=5", "termination.max_position=1.2"}));
}

TEST(ReferenceSamples, OnlyTheRunTheyWereMadeForUsesThem) {
  const ScenarioConfig c = LoadShipped("paper_lemniscate", "tgelqr", {"duration=2"});
  const auto ref = BuildScenarioReference(c);
  const ReferenceSamples samples(*ref, c.sim.ts, 400, 9.81, AttitudeMode::kHeading);
  EXPECT_TRUE(samples.Covers(0.005, 400, 9.81, AttitudeMode::kHeading));
  EXPECT_TRUE(samples.Covers(0.005, 200, 9.81, AttitudeMode::kHeading));   // a shorter run
  EXPECT_FALSE(samples.Covers(0.005, 401, 9.81, AttitudeMode::kHeading));  // a longer one
  EXPECT_FALSE(samples.Covers(0.01, 200, 9.81, AttitudeMode::kHeading));
  EXPECT_FALSE(samples.Covers(0.005, 400, 9.80, AttitudeMode::kHeading));
  EXPECT_FALSE(samples.Covers(0.005, 400, 9.81, AttitudeMode::kMinimumTilt));
  // Another reference's samples are refused, not flown.
  const ScenarioConfig other = LoadShipped("paper_lemniscate", "tgelqr", {"duration=2", "reference.amplitude=1.2"});
  EXPECT_THROW(RunScenario(other, {}, &samples), std::logic_error);
}

// GIVEN a controller that records the state it is given, and sensor.delay_steps = n
// THEN at step k it saw the true state of step max(k − n, 0), exactly.
class Recorder final : public Controller {
 public:
  explicit Recorder(const VehicleParams& model) : model_(model) {}
  Wrench Step(double, const State& x, const FlatOutput&) override {
    seen.push_back(x);
    Wrench u;
    u.thrust = model_.mass * model_.gravity;  // hover
    return u;
  }
  const VehicleParams& model() const override { return model_; }
  void Reset() override { seen.clear(); }
  std::string Name() const override { return "recorder"; }
  std::vector<State> seen;

 private:
  VehicleParams model_;
};

TEST(Engine, SensorDelayLineDeliversTheStateOfNPeriodsBefore) {
  const ScenarioConfig c = LoadShipped("hover", "", {"duration=0.2"});
  const auto ref = BuildScenarioReference(c);
  const VehicleParams plant = BuildPlant(c);
  for (const int delay : {0, 1, 3, 7}) {
    SimOptions o = c.sim;
    o.sensing.truth.delay_steps = delay;
    Recorder recorder(plant);
    const SimResult r = Simulate(plant, recorder, *ref, BuildInitialState(c, plant, *ref), o);
    ASSERT_EQ(recorder.seen.size(), r.log.size());
    for (std::size_t k = 0; k < r.log.size(); ++k) {
      const State& truth = r.log[k >= static_cast<std::size_t>(delay) ? k - delay : 0].x;
      ASSERT_TRUE(SameBits(recorder.seen[k].p_I, truth.p_I) && SameBits(recorder.seen[k].v_I, truth.v_I) &&
                  SameBits(recorder.seen[k].q_IB.coeffs(), truth.q_IB.coeffs()) && SameBits(recorder.seen[k].w_B, truth.w_B))
          << "delay " << delay << " step " << k;
    }
  }
}

// ---- ScenarioLoader: shared samples, and what identifies a reference. ----

LoadOptions Options(std::vector<std::string> overrides, std::string controller = "") {
  LoadOptions o;
  o.controller = std::move(controller);
  o.overrides = std::move(overrides);
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return o;
}

TEST(ScenarioLoader, SharesReferenceSamplesFromTheSecondRunOfAReference) {
  const ScenarioLoader loader;
  const std::string path = SourcePath("scenarios/paper_lemniscate.yaml");
  const Scenario a = loader.Load(path, Options({"vehicle.mass=0.06"}, "tgelqr"));
  const Scenario b = loader.Load(path, Options({"vehicle.mass=0.07"}, "pid"));
  const Scenario other = loader.Load(path, Options({"reference.frequency=0.4"}));
  EXPECT_EQ(loader.ReferenceSamplesFor(a), nullptr);  // the first asks: it flies without
  const auto shared = loader.ReferenceSamplesFor(b);
  ASSERT_NE(shared, nullptr);
  EXPECT_EQ(loader.ReferenceSamplesFor(a), shared);   // one reference, one set, whatever the mass
  EXPECT_EQ(loader.ReferenceSamplesFor(other), nullptr);
  EXPECT_NE(loader.ReferenceSamplesFor(other), shared);
  EXPECT_TRUE(shared->Covers(a.config().sim.ts, 5000, 9.81, AttitudeMode::kHeading));
  EXPECT_EQ(shared->bytes(), 5001 * sizeof(FlatReference));
}

// GIVEN one loader and loads that fly the same reference (the configured one, or a take-off
// rising to it from the same ground start)
// THEN they fly one Reference object, built once; a different reference, or a take-off starting
// elsewhere, is another object; and the flown reference evaluates bit for bit as a freshly built
// one (BuildScenarioReference) at every control instant.
TEST(ScenarioLoader, BuildsEachReferenceOnceAndSharesIt) {
  const ScenarioLoader loader;
  const std::string lemniscate = SourcePath("scenarios/paper_lemniscate.yaml");
  const Scenario a = loader.Load(lemniscate, Options({"vehicle.mass=0.06"}, "tgelqr"));
  const Scenario b = loader.Load(lemniscate, Options({"vehicle.mass=0.07"}, "pid"));
  const Scenario other = loader.Load(lemniscate, Options({"reference.frequency=0.4"}));
  EXPECT_EQ(&a.reference(), &b.reference());
  EXPECT_EQ(a.reference_key(), b.reference_key());
  EXPECT_NE(&a.reference(), &other.reference());
  EXPECT_NE(a.reference_key(), other.reference_key());

  const std::string takeoff = SourcePath("scenarios/takeoff_lemniscate.yaml");
  const Scenario t1 = loader.Load(takeoff, Options({}, "tgelqr"));
  const Scenario t2 = loader.Load(takeoff, Options({}, "pid"));
  const Scenario heavier = loader.Load(takeoff, Options({"vehicle.mass=0.07"}));  // rests deeper
  EXPECT_EQ(&t1.reference(), &t2.reference());
  EXPECT_NE(&t1.reference(), &heavier.reference());
  EXPECT_NE(t1.reference_key(), heavier.reference_key());

  for (const Scenario* s : {&a, &other, &t1, &heavier}) {
    const auto fresh = BuildScenarioReference(s->config());
    EXPECT_EQ(s->reference().Name(), fresh->Name());
    const long n = std::llround(s->config().sim.duration / s->config().sim.ts);
    for (long k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) * s->config().sim.ts;
      const FlatOutput x = s->reference().Evaluate(t), y = fresh->Evaluate(t);
      ASSERT_TRUE(SameBits(x.p_I, y.p_I) && SameBits(x.v_I, y.v_I) && SameBits(x.a_I, y.a_I) &&
                  SameBits(x.j_I, y.j_I) && SameBits(x.s_I, y.s_I) && x.yaw == y.yaw)
          << s->config().name << " at t = " << t;
    }
  }
}

// GIVEN a scenario loaded once (LoadScenario: configuration, plant, model and reference built)
// WHEN it is flown twice, and once more from its configuration alone (built anew)
// THEN the three runs are the same to the bit: a run reads the Scenario and changes nothing in it.
TEST(Scenario, FliesTheSameEveryTimeAndAsItsConfigurationBuiltAnew) {
  const Scenario s = LoadScenario(SourcePath("scenarios/waypoints_minsnap.yaml"), Options({}, "tgelqr"));
  SampleOutput keep;
  keep.keep_log = true;
  const RunResult first = RunScenario(s, keep), second = RunScenario(s, keep);
  const RunResult rebuilt = RunScenario(s.config(), keep);
  ASSERT_EQ(first.sim.log.size(), second.sim.log.size());
  ASSERT_EQ(first.sim.log.size(), rebuilt.sim.log.size());
  for (std::size_t i = 0; i < first.sim.log.size(); ++i) {
    ASSERT_TRUE(SameBits(first.sim.log[i].x.p_I, second.sim.log[i].x.p_I)) << i;
    ASSERT_TRUE(SameBits(first.sim.log[i].x.p_I, rebuilt.sim.log[i].x.p_I)) << i;
  }
  EXPECT_EQ(first.report.metrics.rmse_position_3d, rebuilt.report.metrics.rmse_position_3d);
}

// A take-off segment is part of the flown reference: its duration and the ground start it rises
// from (which moves with the plant's weight) must not share another take-off's samples. Before,
// the thrust-feasibility samples were keyed by the reference section only, so a sweep over
// takeoff.duration checked every run against the first one's take-off.
TEST(ScenarioLoader, TakeoffDurationIsPartOfTheReference) {
  const std::string path = SourcePath("scenarios/takeoff_lemniscate.yaml");
  const LoadOptions slow = Options({});
  const LoadOptions fast = Options({"takeoff.duration=0.25"});
  ASSERT_NO_THROW(LoadScenarioConfig(path, slow));
  ASSERT_THROW(LoadScenarioConfig(path, fast), ConfigError);  // too steep a climb for the rotors
  const ScenarioLoader loader;
  ASSERT_NO_THROW(loader.Load(path, slow));
  EXPECT_THROW(loader.Load(path, fast), ConfigError);
  // And the samples of two take-offs are two.
  const Scenario a = loader.Load(path, Options({}));
  const Scenario b = loader.Load(path, Options({"takeoff.duration=2.5"}));
  const Scenario heavier = loader.Load(path, Options({"vehicle.mass=0.07"}));
  EXPECT_EQ(loader.ReferenceSamplesFor(a), nullptr);  // the first ask for the shipped take-off
  ASSERT_NE(loader.ReferenceSamplesFor(a), nullptr);  // the second
  EXPECT_EQ(loader.ReferenceSamplesFor(b), nullptr);
  EXPECT_EQ(loader.ReferenceSamplesFor(heavier), nullptr);  // rests deeper: starts elsewhere
}

// GIVEN a loader whose budget takes one reference's thrust-feasibility samples but not two
// WHEN a second reference (and a second take-off, rising from a heavier vehicle's start) is loaded
// twice
// THEN each of those loads builds its own, as LoadScenario does, with the same result: a reference
// whose samples the budget cannot take is not kept. Before, the reference was kept while only its
// samples were refused, so a sweep over many distinct references (a take-off's start moves with
// every mass of a Monte Carlo) kept one per run, however full the budget.
TEST(ScenarioLoader, KeepsNoReferenceWhoseSamplesTheBudgetCannotTake) {
  for (const char* name : {"paper_lemniscate", "takeoff_lemniscate"}) {
    const std::string path = SourcePath(std::string("scenarios/") + name + ".yaml");
    const ScenarioConfig c = LoadScenarioConfig(path, Options({}));
    // SampleSpecificThrust's t and ‖g e3 − a‖ at floor(duration / ts) + 2 instants.
    const std::size_t thrust_bytes = 2 * (static_cast<std::size_t>(std::floor(c.sim.duration / c.sim.ts)) + 2) * sizeof(double);
    const ScenarioLoader loader(thrust_bytes + thrust_bytes / 2);
    const std::vector<std::string> second = {c.takeoff ? "vehicle.mass=0.07" : "reference.frequency=0.4"};
    const Scenario a1 = loader.Load(path, Options({}));
    const Scenario a2 = loader.Load(path, Options({}, "tgelqr"));
    EXPECT_EQ(&a1.reference(), &a2.reference()) << name;  // within the budget: built once
    const Scenario b1 = loader.Load(path, Options(second));
    const Scenario b2 = loader.Load(path, Options(second, "tgelqr"));
    EXPECT_EQ(b1.reference_key(), b2.reference_key()) << name;
    EXPECT_NE(&b1.reference(), &b2.reference()) << name;  // beyond it: built per load
    EXPECT_EQ(loader.ReferenceSamplesFor(b1), nullptr) << name;
    EXPECT_EQ(loader.ReferenceSamplesFor(b2), nullptr) << name;
    const RunResult alone = RunScenario(LoadScenario(path, Options(second)));
    const RunResult loaded = RunScenario(b1);
    EXPECT_EQ(alone.report.metrics.rmse_position_3d, loaded.report.metrics.rmse_position_3d) << name;
  }
}

// GIVEN one loader shared by four threads, as a sweep's workers share it, each loading and flying
// a take-off or waypoint scenario (two controllers × two masses, so threads share one flight or
// waypoint plan, one take-off per mass, thrust samples and, from the second run, ReferenceSamples)
// THEN every run is the run LoadScenario and RunScenario fly alone, to the bit: nothing that runs
// share is changed by flying. (scripts/test-tsan runs this under ThreadSanitizer, which reports
// any unsynchronised access among the threads.)
TEST(ScenarioLoader, RunsOnSeveralThreadsAreTheRunsFlownAlone) {
  struct Job {
    std::string path;
    LoadOptions options;
    RunResult result;
  };
  std::vector<Job> jobs;
  for (const char* name : {"takeoff_lemniscate", "waypoints_minsnap"})
    for (const char* controller : {"pid", "tgelqr"})
      for (const char* mass : {"vehicle.mass=0.063", "vehicle.mass=0.07"})
        jobs.push_back({SourcePath(std::string("scenarios/") + name + ".yaml"), Options({"duration=4", mass}, controller), {}});
  const ScenarioLoader loader;
  std::atomic<std::size_t> next{0};
  SampleOutput keep;
  keep.keep_log = true;
  std::vector<std::thread> threads;
  for (int w = 0; w < 4; ++w) {
    threads.emplace_back([&] {
      for (std::size_t i = next++; i < jobs.size(); i = next++) {
        const Scenario s = loader.Load(jobs[i].path, jobs[i].options);
        const auto samples = loader.ReferenceSamplesFor(s);
        jobs[i].result = RunScenario(s, keep, samples.get());
      }
    });
  }
  for (auto& t : threads) t.join();
  for (const Job& j : jobs) {
    const RunResult alone = RunScenario(LoadScenario(j.path, j.options), keep);
    const std::string what = j.path + " " + j.options.controller + " " + j.options.overrides.back();
    ASSERT_EQ(j.result.sim.log.size(), alone.sim.log.size()) << what;
    for (std::size_t k = 0; k < alone.sim.log.size(); ++k)
      ASSERT_TRUE(SameBits(j.result.sim.log[k].x.p_I, alone.sim.log[k].x.p_I) &&
                  SameBits(j.result.sim.log[k].x.q_IB.coeffs(), alone.sim.log[k].x.q_IB.coeffs()))
          << what << " sample " << k;
    EXPECT_EQ(j.result.report.metrics.rmse_position_3d, alone.report.metrics.rmse_position_3d) << what;
  }
}

// ---- The TG-ELQR hover design, computed once per run. ----

// GIVEN the design the scenario's load computed
// THEN every run's controller takes it (the same object), with the gains a fresh design gives bit
// for bit; a model or weights that changed after loading are designed anew.
TEST(TgElqrHoverDesign, ReusedOnlyForTheInputsItWasMadeFrom) {
  LoadOptions o;
  o.controller = "tgelqr_integral";
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  const Scenario scenario = LoadScenario(SourcePath("scenarios/paper_lemniscate.yaml"), o);
  const ScenarioConfig& c = scenario.config();
  const TgElqrParams& params = c.controller.Params<TgElqrParams>();
  const VehicleParams model = BuildControllerModel(BuildVehicle(c.vehicle), c.controller.model);
  const TgElqrController fresh(params, model);
  const auto built = scenario.MakeController(), again = scenario.MakeController();
  const auto& reused = dynamic_cast<const TgElqrController&>(*built);
  const std::shared_ptr<const TgElqrHoverDesign> design = reused.hover_design();
  ASSERT_NE(design, nullptr);
  EXPECT_EQ(dynamic_cast<const TgElqrController&>(*again).hover_design(), design);
  EXPECT_TRUE(SameBits(reused.hover_gains().K, fresh.hover_gains().K));
  EXPECT_EQ(reused.hover_gains().care_residual, fresh.hover_gains().care_residual);

  // A heavier model (B = −e3/m changes) and other Bryson weights (Q changes): designed again.
  VehicleParams heavier = model;
  heavier.mass *= 1.2;
  const TgElqrController heavy(params, heavier, design);
  EXPECT_NE(heavy.hover_design(), design);
  EXPECT_TRUE(SameBits(heavy.hover_gains().K, TgElqrController(params, heavier).hover_gains().K));
  TgElqrParams weights = params;
  weights.max_position_error.z() = 0.5;
  const TgElqrController tighter(weights, model, design);
  EXPECT_NE(tighter.hover_design(), design);
  EXPECT_TRUE(SameBits(tighter.hover_gains().K, TgElqrController(weights, model).hover_gains().K));
  // Without integral action the state has 9 dimensions, not 12: not the same design either.
  TgElqrParams plain = params;
  plain.integral_action = false;
  EXPECT_EQ(TgElqrController(plain, model, design).hover_gains().K.cols(), 9);
}

}  // namespace
}  // namespace mambosim
