#include <mambosim/metrics/metric_table.h>

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace mambosim {
namespace {

using G = MetricGroup;

// name, unit, label, description, group, integer, summary, statistics, compare, headline, digits, get
const std::vector<MetricDef> kTable = {
    {"samples", "", "samples", "control steps inside the evaluation window", G::kTracking, true, true, false, false,
     false, 6, [](const RunNumbers& r) { return static_cast<double>(r.metrics.samples); }},
    {"rmse_position_x_m", "m", "position RMSE x", "RMS of the x position error (NED)", G::kTracking, false, true,
     true, true, false, 4, [](const RunNumbers& r) { return r.metrics.rmse_position.x(); }},
    {"rmse_position_y_m", "m", "position RMSE y", "RMS of the y position error (NED)", G::kTracking, false, true,
     true, true, false, 4, [](const RunNumbers& r) { return r.metrics.rmse_position.y(); }},
    {"rmse_position_z_m", "m", "position RMSE z", "RMS of the z position error (NED, down)", G::kTracking, false,
     true, true, true, false, 4, [](const RunNumbers& r) { return r.metrics.rmse_position.z(); }},
    {"rmse_position_3d_m", "m", "position RMSE 3-D", "RMS of the 3-D position error", G::kTracking, false, true,
     true, true, true, 4, [](const RunNumbers& r) { return r.metrics.rmse_position_3d; }},
    {"max_position_error_m", "m", "max position error", "largest 3-D position error", G::kTracking, false, true,
     true, true, true, 4, [](const RunNumbers& r) { return r.metrics.max_position_error; }},
    {"final_position_error_m", "m", "final position error", "3-D position error at the window's last sample",
     G::kTracking, false, true, true, true, false, 4,
     [](const RunNumbers& r) { return r.metrics.final_position_error; }},
    {"rmse_velocity_mps", "m/s", "velocity RMSE", "RMS of the 3-D velocity error", G::kTracking, false, true, true,
     true, false, 4, [](const RunNumbers& r) { return r.metrics.rmse_velocity_3d; }},
    {"rms_attitude_error_deg", "deg", "attitude error RMS",
     "RMS of the angle of q_ref* ⊗ q (q_ref from the flatness map of the reference)", G::kTracking, false, true, true,
     true, true, 3, [](const RunNumbers& r) { return r.metrics.rms_attitude_error_deg; }},
    {"rms_thrust_n", "N", "thrust RMS", "RMS of the commanded collective thrust", G::kTracking, false, true, true, true,
     false, 4, [](const RunNumbers& r) { return r.metrics.rms_thrust; }},
    {"rms_torque_nm", "N m", "torque RMS", "RMS of the commanded body torque's magnitude", G::kTracking, false, true,
     true, true, false, 3, [](const RunNumbers& r) { return r.metrics.rms_torque; }},
    {"saturation_fraction", "fraction", "motor saturation", "fraction of steps with any motor command at a limit",
     G::kTracking, false, true, true, true, false, 3,
     [](const RunNumbers& r) { return r.metrics.saturation_fraction; }},
    {"estimation_rmse_position_x_m", "m", "estimation RMSE x", "RMS of the estimated − true x position",
     G::kEstimation, false, false, true, false, false, 4,
     [](const RunNumbers& r) { return r.metrics.estimation_rmse_position.x(); }},
    {"estimation_rmse_position_y_m", "m", "estimation RMSE y", "RMS of the estimated − true y position",
     G::kEstimation, false, false, true, false, false, 4,
     [](const RunNumbers& r) { return r.metrics.estimation_rmse_position.y(); }},
    {"estimation_rmse_position_z_m", "m", "estimation RMSE z", "RMS of the estimated − true z position",
     G::kEstimation, false, false, true, false, false, 4,
     [](const RunNumbers& r) { return r.metrics.estimation_rmse_position.z(); }},
    {"estimation_rmse_position_3d_m", "m", "estimation RMSE 3-D", "RMS of the 3-D estimated − true position",
     G::kEstimation, false, false, true, false, false, 4,
     [](const RunNumbers& r) { return r.metrics.estimation_rmse_position_3d; }},
    {"estimation_rmse_velocity_mps", "m/s", "estimation velocity RMSE", "RMS of the 3-D estimated − true velocity",
     G::kEstimation, false, false, true, false, false, 4,
     [](const RunNumbers& r) { return r.metrics.estimation_rmse_velocity_3d; }},
    {"estimation_rms_attitude_error_deg", "deg", "estimation attitude RMS", "RMS of the angle of q_true* ⊗ q_est",
     G::kEstimation, false, false, true, false, false, 3,
     [](const RunNumbers& r) { return r.metrics.estimation_rms_attitude_error_deg; }},
    {"cvode_steps", "", "CVODE steps", "integrator steps over the run", G::kSolver, true, true, true, false, false, 6,
     [](const RunNumbers& r) { return static_cast<double>(r.cvode.steps); }},
    {"cvode_rhs_evals", "", "CVODE RHS evaluations", "right-hand-side evaluations over the run", G::kSolver, true,
     true, true, false, false, 6, [](const RunNumbers& r) { return static_cast<double>(r.cvode.rhs_evals); }},
    {"cvode_error_test_failures", "", "CVODE error-test failures", "steps rejected by the local error test",
     G::kSolver, true, false, true, false, false, 6,
     [](const RunNumbers& r) { return static_cast<double>(r.cvode.error_test_failures); }},
    {"cvode_nonlinear_failures", "", "CVODE nonlinear failures", "nonlinear solver convergence failures",
     G::kSolver, true, false, true, false, false, 6,
     [](const RunNumbers& r) { return static_cast<double>(r.cvode.nonlinear_failures); }},
    {"cvode_reinits", "", "CVODE re-inits", "CVodeReInit calls (restart: reinit makes one per control period)",
     G::kSolver, true, false, true, false, false, 6,
     [](const RunNumbers& r) { return static_cast<double>(r.cvode.reinits); }},
    {"cvode_fallback_reinits", "", "CVODE fallback re-inits",
     "continue-mode periods that failed across the command jump and were retried from a re-init", G::kSolver, true,
     false, true, false, false, 6, [](const RunNumbers& r) { return static_cast<double>(r.cvode.fallback_reinits); }},
    {"simulated_time_s", "s", "simulated time", "simulated time the run reached", G::kRun, false, true, true, false,
     false, 4, [](const RunNumbers& r) { return r.simulated_time; }},
};

// Before this version summary.csv abbreviated five metrics.json names and metrics.json nested
// the per-axis RMSE and the CVODE counters; a nested key is listed by its dotted path.
const std::vector<std::pair<const char*, const char*>> kRenamed = {
    {"rmse_x_m", "rmse_position_x_m"},
    {"rmse_y_m", "rmse_position_y_m"},
    {"rmse_z_m", "rmse_position_z_m"},
    {"rmse_3d_m", "rmse_position_3d_m"},
    {"max_error_m", "max_position_error_m"},
    {"final_error_m", "final_position_error_m"},
    {"rms_attitude_deg", "rms_attitude_error_deg"},
    {"rmse_position_m.x", "rmse_position_x_m"},
    {"rmse_position_m.y", "rmse_position_y_m"},
    {"rmse_position_m.z", "rmse_position_z_m"},
    {"rmse_position_m.3d", "rmse_position_3d_m"},
    {"estimation_rmse_position_m.x", "estimation_rmse_position_x_m"},
    {"estimation_rmse_position_m.y", "estimation_rmse_position_y_m"},
    {"estimation_rmse_position_m.z", "estimation_rmse_position_z_m"},
    {"estimation_rmse_position_m.3d", "estimation_rmse_position_3d_m"},
    {"cvode.steps", "cvode_steps"},
    {"cvode.rhs_evals", "cvode_rhs_evals"},
    {"cvode.error_test_failures", "cvode_error_test_failures"},
    {"cvode.nonlinear_failures", "cvode_nonlinear_failures"},
    {"cvode.reinits", "cvode_reinits"},
    {"cvode.fallback_reinits", "cvode_fallback_reinits"},
};

}  // namespace

const std::vector<MetricDef>& MetricTable() { return kTable; }

const MetricDef* FindMetric(std::string_view name) {
  for (const auto& m : kTable)
    if (name == m.name) return &m;
  return nullptr;
}

const std::vector<const MetricDef*>& SummaryMetrics(bool estimation) {
  static const auto kSummary = [](bool with_estimation) {
    std::vector<const MetricDef*> v;
    for (const auto& m : kTable)
      if (m.summary || (with_estimation && m.group == MetricGroup::kEstimation)) v.push_back(&m);
    return v;
  };
  static const std::vector<const MetricDef*> kNominal = kSummary(false), kEstimated = kSummary(true);
  return estimation ? kEstimated : kNominal;
}

const char* RenamedMetric(std::string_view old_name) {
  for (const auto& [old, now] : kRenamed)
    if (old_name == old) return now;
  return nullptr;
}

std::vector<std::string> MetricNames(bool (*keep)(const MetricDef&)) {
  std::vector<std::string> names;
  for (const auto& m : kTable)
    if (!keep || keep(m)) names.emplace_back(m.name);
  return names;
}

std::string UnknownMetricMessage(std::string_view name, const std::vector<std::string>& known) {
  const char* now = RenamedMetric(name);
  if (now && std::find(known.begin(), known.end(), now) != known.end())
    return fmt::format("metric {} was renamed {} in this version", name, now);
  return fmt::format("unknown metric {} (known: {})", name, fmt::join(known, ", "));
}

std::string FormatMetricCell(const MetricDef& m, double value) {
  return fmt::format("{:.{}g}", value, m.digits);
}

}  // namespace mambosim
