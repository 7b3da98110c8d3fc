// rk4_floor: the process-time floor of a `mambosim run`. The same flight — the scenario loaded the
// same way, the same plant derivatives (docs/design.md §2), the same controller at the same 200 Hz
// zero-order hold, the same 42-column timeseries.csv written by the same formatter — but the
// plant integrated by a hand-written classical fixed-step RK4 loop on a stack-allocated state
// instead of CVODE, with no metrics.json, no resolved.yaml and no checks beyond the flight itself.
// Its whole-process time is what a run costs with nothing around the simulation; `mambosim run`
// is compared against it in docs/performance.md.
//
//   rk4_floor SCENARIO.yaml [--controller NAME] [--set KEY=VALUE]... [--substeps N] [--out DIR]
//
// Only what paper-style benchmarks use: a noise-free, undelayed sensor and no disturbances (the
// program refuses other scenarios rather than fly a different flight). N RK4 steps per control
// period (default 1, h = 5 ms: on paper_lemniscate its positions differ from `mambosim run`'s by at
// most 0.082 mm (pid) and 0.028 mm (tgelqr), the same with N = 2 and 4 — the CVODE run's own error
// at its default tolerances, so the floor is at least as accurate as the run it bounds).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include <mambosim/scenario/config.h>
#include <mambosim/sim/timeseries.h>
#include <mambosim/model/allocator.h>
#include <mambosim/model/vehicle.h>

namespace {
using namespace mambosim;

struct Args {
  std::string scenario;
  LoadOptions load;
  int substeps = 1;
  std::string out = "runs/rk4_floor";
};

[[noreturn]] void Usage(const char* why) {
  std::fprintf(stderr, "rk4_floor: %s\nusage: rk4_floor SCENARIO.yaml [--controller NAME] [--set KEY=VALUE]... [--substeps N] [--out DIR]\n",
               why);
  std::exit(2);
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(("missing value after " + arg).c_str());
      return argv[++i];
    };
    if (arg == "--controller") a.load.controller = value();
    else if (arg == "--set") a.load.overrides.push_back(value());
    else if (arg == "--out") a.out = value();
    else if (arg == "--substeps") {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (*end != '\0' || n < 1 || n > 100000) Usage("--substeps needs an integer in [1, 100000]");
      a.substeps = static_cast<int>(n);
    } else if (!arg.empty() && arg[0] == '-') Usage(("unknown option " + arg).c_str());
    else if (a.scenario.empty()) a.scenario = arg;
    else Usage("one scenario only");
  }
  if (a.scenario.empty()) Usage("no scenario given");
  a.load.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return a;
}

// x + h·k as a State (the quaternion is advanced as a 4-vector, like CVODE's state vector).
State Add(const State& x, double h, const StateDerivative& k) {
  State y;
  y.p_I = x.p_I + h * k.p_I_dot;
  y.v_I = x.v_I + h * k.v_I_dot;
  y.q_IB.coeffs() = x.q_IB.coeffs() + h * Vector4d(k.q_IB_dot[1], k.q_IB_dot[2], k.q_IB_dot[3], k.q_IB_dot[0]);
  y.w_B = x.w_B + h * k.w_B_dot;
  y.rotor_speed = x.rotor_speed + h * k.rotor_speed_dot;
  return y;
}

// One classical RK4 step with the command held (Runge 1895, Kutta 1901; the 1-2-2-1 weights).
State Rk4Step(const VehicleParams& plant, const State& x, const Vector4d& cmd, double h) {
  const StateDerivative k1 = CalcTimeDerivatives(plant, x, cmd);
  const StateDerivative k2 = CalcTimeDerivatives(plant, Add(x, 0.5 * h, k1), cmd);
  const StateDerivative k3 = CalcTimeDerivatives(plant, Add(x, 0.5 * h, k2), cmd);
  const StateDerivative k4 = CalcTimeDerivatives(plant, Add(x, h, k3), cmd);
  StateDerivative sum;
  sum.p_I_dot = k1.p_I_dot + 2.0 * (k2.p_I_dot + k3.p_I_dot) + k4.p_I_dot;
  sum.v_I_dot = k1.v_I_dot + 2.0 * (k2.v_I_dot + k3.v_I_dot) + k4.v_I_dot;
  sum.q_IB_dot = k1.q_IB_dot + 2.0 * (k2.q_IB_dot + k3.q_IB_dot) + k4.q_IB_dot;
  sum.w_B_dot = k1.w_B_dot + 2.0 * (k2.w_B_dot + k3.w_B_dot) + k4.w_B_dot;
  sum.rotor_speed_dot = k1.rotor_speed_dot + 2.0 * (k2.rotor_speed_dot + k3.rotor_speed_dot) + k4.rotor_speed_dot;
  return Add(x, h / 6.0, sum);
}

int Fly(const Args& a) {
  const ScenarioConfig c = LoadScenarioConfig(a.scenario, a.load);
  const SimOptions& o = c.sim;
  const TruthPathParams quiet;
  const DisturbanceOptions calm;
  if (o.sensing.truth.delay_steps != quiet.delay_steps || o.sensing.truth.position_noise != 0.0 || o.sensing.truth.velocity_noise != 0.0 ||
      o.sensing.truth.attitude_noise != 0.0 || o.sensing.truth.rate_noise != 0.0 || o.effects.disturbance.force_I != calm.force_I ||
      o.effects.disturbance.torque_B != calm.torque_B || o.effects.disturbance.drag_coefficient != 0.0 ||
      o.effects.actuator.delay_steps != 0 || c.vehicle.motor_time_constant <= 0.0) {
    std::fprintf(stderr, "rk4_floor: %s uses sensor noise or delay, actuator delay, disturbances or no motor lag; "
                         "the floor flies only the plain benchmark\n", a.scenario.c_str());
    return 2;
  }
  const VehicleParams plant = BuildPlant(c);  // as lib/mambosim/scenario/output.cpp builds the flight
  const VehicleParams model = BuildControllerModel(BuildVehicle(c.vehicle), c.controller.model);
  const auto ref = MakeReference(c.reference);
  const auto controller = BuildController(c.controller, ControllerContext{model, c.sim.ts, OnboardSensors(c.sim)});
  const Allocator allocator(controller->model(), plant);
  State x = BuildInitialState(c, plant, *ref);

  std::filesystem::create_directories(a.out);
  TimeseriesCsvWriter csv((std::filesystem::path(a.out) / TimeseriesFileName(c.output.format)).string(),
                          c.output.decimation, c.output.format);
  const long n_steps = std::lround(o.duration / o.ts);
  const double h = o.ts / a.substeps;
  for (long k = 0;; ++k) {
    Sample s;
    s.t = static_cast<double>(k) * o.ts;
    s.x = x;
    s.ref = ref->Evaluate(s.t);
    s.u = controller->Step(s.t, x, s.ref);
    const Allocation allocation = allocator.Allocate(s.u);
    s.motor_cmd = allocation.motor_cmd;
    s.saturated = allocation.saturated;
    controller->Allocated(allocation);
    csv.Add(s);
    if (k == n_steps) break;
    for (int i = 0; i < a.substeps; ++i) x = Rk4Step(plant, x, s.motor_cmd, h);
    x.q_IB.normalize();
  }
  csv.Commit();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Fly(Parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rk4_floor: %s\n", e.what());
    return 1;
  }
}
