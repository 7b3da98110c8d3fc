#pragma once
/// CVODE adapter: the only user of SUNDIALS in mambosim (docs/contributing.md). Integrates ẏ = f(t, y) exactly
/// to each requested time (stop time), with the restart strategy at input discontinuities chosen
/// by the caller (docs/design.md §3).

#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

namespace mambosim {

/// Linear multistep family and its nonlinear solver.
enum class CvodeMethod {
  kAdams,  // Adams–Moulton, fixed-point iteration (non-stiff)
  kBdf     // BDF, Newton iteration with a dense direct linear solver
};

/// What happens at a control instant, where the held input jumps.
enum class CvodeRestart {
  kReinit,   // CVodeReInit every period: history dropped, order 1 restart at the discontinuity
  kContinue  // keep the Nordsieck history across the jump (stop time only); error control copes,
             // and a period whose step fails there is retried once from a re-init
};

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::kAdams;
  CvodeRestart restart = CvodeRestart::kContinue;  // chosen by measurement: docs/performance.md
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0.0;        // s; 0 = no limit
  long max_steps = 5000;        // per Advance call
  int max_order = 0;            // 0 = CVODE's default (Adams 12, BDF 5)
  bool initial_step_hint = true;  // kReinit: start each period with the last accepted step size
  bool fast_vector_ops = true;    // optimised N_Vector kernels (fast_nvector.h); false = SUNDIALS'
};

/// Counters accumulated over the integrator's life (CVODE's own statistics).
struct CvodeStats {
  long steps = 0;
  long rhs_evals = 0;
  long error_test_failures = 0;
  long nonlinear_failures = 0;
  long reinits = 0;           // CVodeReInit calls (kReinit: one per period)
  long fallback_reinits = 0;  // kContinue periods that failed across the jump and were restarted
};

/// Outcome of one Advance call.
struct CvodeOutcome {
  bool ok = true;
  int flag = 0;          // CVODE return flag (CV_SUCCESS, CV_TSTOP_RETURN, or a failure < 0)
  std::string message;   // CVODE's error text on failure
};

class CvodeIntegrator {
 public:
  /// f(t, y, ydot): y and ydot are n-vectors; must not throw.
  using Rhs = std::function<void(double t, const double* y, double* ydot)>;

  CvodeIntegrator(int n, Rhs rhs, const CvodeOptions& options);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Start (or restart) at t0 from y0.
  void Reset(double t0, const Eigen::VectorXd& y0);

  /// Integrate from the current time to exactly t_target. If `y_modified` the caller changed the
  /// state since the last call (e.g. renormalised the quaternion) and the history is restarted.
  /// On success y holds y(t_target). On failure y holds the last state CVODE reached.
  CvodeOutcome Advance(double t_target, Eigen::VectorXd& y, bool y_modified);

  double time() const { return t_; }
  CvodeStats stats() const;
  static std::string FlagName(int flag);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
};

}  // namespace mambosim
