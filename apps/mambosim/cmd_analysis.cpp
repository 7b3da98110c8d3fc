// gains, reference.

#include <charconv>
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include <mambosim/control/tgelqr.h>
#include <mambosim/io/dir_lock.h>
#include <mambosim/io/io_error.h>
#include <mambosim/scenario/output.h>
#include <mambosim/trajectory/min_snap.h>

namespace mambosim::app {
namespace {
namespace fs = std::filesystem;

void PrintGains(const Scenario& scenario, bool json) {
  const ScenarioConfig& c = scenario.config();
  const std::unique_ptr<Controller> made = scenario.MakeController();
  const auto* ctrl = dynamic_cast<const TgElqrController*>(made.get());
  if (!ctrl) {
    throw std::runtime_error(fmt::format("gains: controller '{}' has no LQR gains (try --controller tgelqr)",
                                         c.controller.name));
  }
  const TgElqrGains& g = ctrl->hover_gains();
  const bool integral = g.K.cols() > 9;
  if (json) {
    nlohmann::ordered_json j;
    j["controller"] = c.controller.name;
    j["rows"] = {"dF", "dp", "dq", "dr"};
    std::vector<std::string> cols = {"dpx", "dpy", "dpz", "dvx", "dvy", "dvz", "dthx", "dthy", "dthz"};
    if (integral) cols.insert(cols.end(), {"xix", "xiy", "xiz"});
    j["columns"] = cols;
    j["K"] = nlohmann::json::array();
    for (int r = 0; r < g.K.rows(); ++r) {
      std::vector<double> row(g.K.cols());
      for (int k = 0; k < g.K.cols(); ++k) row[k] = g.K(r, k);
      j["K"].push_back(row);
    }
    j["poles"] = nlohmann::json::array();
    for (int i = 0; i < g.closed_loop_poles.size(); ++i)
      j["poles"].push_back({g.closed_loop_poles[i].real(), g.closed_loop_poles[i].imag()});
    j["stable"] = g.stable;
    j["care_residual"] = g.care_residual;
    PrintOutput("{}\n", j.dump(2));
    return;
  }
  PrintOutput("TG-ELQR hover gain K ({}x{}), u = u_ref - K x~   [controller {}]\n", g.K.rows(), g.K.cols(),
             c.controller.name);
  PrintOutput("{:>6}", "");
  const char* names[] = {"dp_x", "dp_y", "dp_z", "dv_x", "dv_y", "dv_z", "dth_x", "dth_y", "dth_z", "xi_x", "xi_y", "xi_z"};
  for (int k = 0; k < g.K.cols(); ++k) PrintOutput("{:>11}", names[k]);
  PrintOutput("\n");
  const char* rows[] = {"dF", "dp", "dq", "dr"};
  for (int r = 0; r < g.K.rows(); ++r) {
    PrintOutput("{:>6}", rows[r]);
    // Entries below 1e-12·max are round-off of structural zeros: shown as 0.
    for (int k = 0; k < g.K.cols(); ++k)
      PrintOutput("{:>11.4g}", std::abs(g.K(r, k)) < 1e-12 * g.K.cwiseAbs().maxCoeff() ? 0.0 : g.K(r, k));
    PrintOutput("\n");
  }
  PrintOutput("closed-loop poles (rad/s):\n");
  for (int i = 0; i < g.closed_loop_poles.size(); ++i) {
    const auto p = g.closed_loop_poles[i];
    PrintOutput("  {:>10.4f} {} {:.4f}i\n", p.real(), p.imag() < 0 ? "-" : "+", std::abs(p.imag()));
  }
  PrintOutput("stable: {}   (CARE residual {:.2e})\n", g.stable ? "yes" : "NO", g.care_residual);
}

void WriteReference(const Scenario& scenario, const std::string& out_dir) {
  const ScenarioConfig& c = scenario.config();
  const Reference& ref = scenario.reference();
  const DirectoryLock lock(out_dir);  // creates it; one writer at a time
  // Streamed in 64 KiB chunks: a run of 10⁷ control periods (the most there can be) is ~3 GB of CSV.
  AtomicFile file((fs::path(out_dir) / "reference.csv").string());
  std::string csv = "t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,sx,sy,sz,yaw,yaw_rate\n";
  auto put = [&csv](double v, char sep) {
    char buf[32];
    csv.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
    csv.push_back(sep);
  };
  const auto n = static_cast<long>(std::llround(c.sim.duration / c.sim.ts));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * c.sim.ts;
    const FlatOutput f = ref.Evaluate(t);
    put(t, ',');
    for (const Vector3d* v : {&f.p_I, &f.v_I, &f.a_I, &f.j_I, &f.s_I})
      for (int i = 0; i < 3; ++i) put((*v)[i], ',');
    put(f.yaw, ',');
    put(f.yaw_rate, '\n');
    if (csv.size() >= 65536) {
      Interrupts().ThrowIfCancelled();
      file.Write(csv);
      csv.clear();
    }
  }
  file.Write(csv);
  file.Commit();
  if (const auto* w = dynamic_cast<const WaypointReference*>(&ref)) {
    nlohmann::ordered_json j;
    j["waypoints"] = nlohmann::json::array();
    for (const Vector3d& p : w->Waypoints()) j["waypoints"].push_back({p.x(), p.y(), p.z()});
    j["times"] = w->ArrivalTimes();
    j["yaw"] = w->UnwrappedYaws();
    WriteFileAtomic((fs::path(out_dir) / "reference.json").string(), j.dump(2) + "\n");
  }
  PrintOutput("{}: {} samples of the {} reference over {} s → {}/reference.csv{}\n", c.name, n + 1, ref.Name(),
             c.sim.duration, out_dir, dynamic_cast<const WaypointReference*>(&ref) ? " (+ reference.json)" : "");
}

}  // namespace

void AddAnalysisCommands(CLI::App& app) {
  struct GainsArgs {
    CommonOptions common;
    std::string scenario;
    bool json = false;
  };
  auto ga = std::make_shared<GainsArgs>();
  CLI::App* gains = app.add_subcommand("gains", "Print the TG-ELQR hover gain K, closed-loop poles and stability");
  gains->add_option("scenario", ga->scenario, "Scenario YAML file")->required();
  AddCommonOptions(gains, ga->common);
  gains->add_flag("--json", ga->json, "One JSON object: {\"K\": [4 rows], \"poles\": [[re, im]...], \"stable\": ...}");
  gains->callback([ga] { PrintGains(LoadScenario(ga->scenario, MakeLoadOptions(ga->common)), ga->json); });

  struct RefArgs {
    CommonOptions common;
    std::string scenario, out;
  };
  auto ra = std::make_shared<RefArgs>();
  CLI::App* reference = app.add_subcommand(
      "reference", "Sample a scenario's reference at the control rate: DIR/reference.csv (+ reference.json for waypoints)");
  reference->add_option("scenario", ra->scenario, "Scenario YAML file")->required();
  AddCommonOptions(reference, ra->common);
  reference->add_option("--out", ra->out, "Output directory")->required()->check(kNonEmpty);
  reference->callback([ra] { WriteReference(LoadScenario(ra->scenario, MakeLoadOptions(ra->common)), ra->out); });
}

}  // namespace mambosim::app
