// TG-ELQR controller (docs/design.md §5.2): the hover LQR against closed forms of its decoupled
// channels, closed-loop poles, the feed-forward on the reference, the heading rotation of K,
// integral action with anti-windup, the integrated attitude target, and error propagation.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <mambosim/control/care.h>
#include <mambosim/control/tgelqr.h>
#include <mambosim/math/so3.h>
#include <mambosim/model/allocator.h>
#include <mambosim/trajectory/reference.h>

namespace mambosim {
namespace {

using Eigen::Matrix2d;
using Eigen::Matrix3d;

// The Mambo (docs/design.md §2) as the controller's model.
VehicleParams MamboParams() {
  VehicleParams v;
  v.mass = 0.063;
  v.inertia = Vector3d(5.82857e-5, 7.16914e-5, 1.0e-4).asDiagonal();
  const double xy = 0.044123, h = -0.015876;
  v.rotor_position_B = {Vector3d(xy, -xy, h), Vector3d(xy, xy, h), Vector3d(-xy, xy, h),
                        Vector3d(-xy, -xy, h)};
  v.spin = {+1.0, -1.0, +1.0, -1.0};
  v.thrust_coefficient = 4.72e-8;
  v.torque_coefficient = 1.1393e-10;
  v.command_to_speed_sq = 13840.8;
  v.command_min = 10.0;
  v.command_max = 500.0;
  v.motor_time_constant = 0.0;
  v.gravity = 9.81;
  return v;
}

constexpr double kTs = 0.005;  // s, the engine's control period (docs/design.md §3)
// Algebraic identities of O(1) quantities: round-off.
constexpr double kAlgebraTol = 1e-12;
// Gains from two independent CARE solves, or from a closed form: the solver's backward error is
// accepted at 1e-8 but lands near 1e-15 here; K entries are O(1), the condition of these small
// decoupled problems is O(10), so 1e-9 leaves two orders of margin.
constexpr double kGainTol = 1e-9;

// Indices into x̃ = (δp, δv, δθ) and u = (F, p, q, r).
constexpr int kPx = 0, kPy = 1, kPz = 2, kVx = 3, kVy = 4, kVz = 5, kThx = 6, kThy = 7, kThz = 8;
constexpr int kF = 0, kP = 1, kQ = 2, kR = 3;

// The stable roots s of a polynomial in λ = s² (coefficients highest first, monic).
std::vector<std::complex<double>> StableRootsInSquare(const std::vector<double>& c) {
  const int n = static_cast<int>(c.size()) - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) companion(0, i) = -c[i + 1];
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(companion).eigenvalues();
  std::vector<std::complex<double>> s;
  for (int i = 0; i < n; ++i) {
    const std::complex<double> r = std::sqrt(lambda[i]);  // principal root, Re ≥ 0
    s.push_back(-r);
  }
  return s;
}

TEST(TgElqrHoverGain, MatchesTheCareOfTheHoverModel) {
  const TgElqrParams params;
  const VehicleParams v = MamboParams();
  const TgElqrController c(params, v);
  const MatrixXd& K = c.hover_gains().K;
  ASSERT_EQ(K.rows(), 4);
  ASSERT_EQ(K.cols(), 9);
  // GIVEN the hover design model and Bryson weights
  const DesignModel m = TgElqrDesignModel(params, v, Quaterniond::Identity(), Vector3d::Zero(),
                                          Vector3d::Zero());
  const LqrWeights w = BrysonWeights(params);
  // THEN K = R⁻¹ Bᵀ X for the stabilising CARE solution X, whose residual is at round-off
  const CareResult care = SolveCare(m.A, m.B, w.Q, w.R);
  ASSERT_TRUE(care.success) << care.message;
  EXPECT_LT((K - w.R.inverse() * m.B.transpose() * care.X).cwiseAbs().maxCoeff(), kGainTol);
  EXPECT_LT(c.hover_gains().care_residual, 1e-10);
  EXPECT_TRUE(c.hover_gains().stable);
}

TEST(TgElqrHoverGain, DecoupledChannelsMatchClosedForms) {
  // At hover the model splits into: z (δp_z, δv_z; δF), yaw (δθ_z; δr), and two triple
  // integrators x (δp_x, δv_x, δθ_y; δq) with δv̇_x = −g δθ_y and y (δp_y, δv_y, δθ_x; δp) with
  // δv̇_y = +g δθ_x. Bryson weights are diagonal, so K has the same block pattern.
  const TgElqrParams params;
  const VehicleParams v = MamboParams();
  const MatrixXd K = TgElqrController(params, v).hover_gains().K;
  const double m = v.mass;

  // Block pattern: every coupling outside the channels is zero.
  const std::vector<std::pair<int, std::vector<int>>> channels = {
      {kF, {kPz, kVz}}, {kR, {kThz}}, {kQ, {kPx, kVx, kThy}}, {kP, {kPy, kVy, kThx}}};
  for (const auto& [row, cols] : channels) {
    for (int j = 0; j < 9; ++j) {
      if (std::find(cols.begin(), cols.end(), j) == cols.end()) {
        EXPECT_NEAR(K(row, j), 0.0, kGainTol) << "K(" << row << ", " << j << ")";
      }
    }
  }

  // z: double integrator ṗ = v, v̇ = b u, b = −1/m, Q = diag(q1, q2), R = r. With u' = b u the
  // classic result is K' = [√(q1/r'), √(q2/r' + 2√(q1/r'))], r' = r/b², and K = K'/b.
  const double q1 = 1.0 / (1.0 * 1.0), q2 = 1.0 / (2.4 * 2.4), r = 1.0 / (0.5 * 0.5);
  const double b = -1.0 / m, r_prime = r / (b * b);
  const double k1 = std::sqrt(q1 / r_prime) / b;
  const double k2 = std::sqrt(q2 / r_prime + 2.0 * std::sqrt(q1 / r_prime)) / b;
  EXPECT_NEAR(K(kF, kPz), k1, kGainTol);  // −0.5 N/m: too low (δp_z > 0) → more thrust
  EXPECT_NEAR(K(kF, kVz), k2, kGainTol);

  // yaw: single integrator, K = √(q/r) = √((1/2²)/(1/2²)) = 1.
  EXPECT_NEAR(K(kR, kThz), 1.0, kGainTol);

  // x and y are mirror images: K(q, ·) on (δp_x, δv_x, δθ_y) = −K(p, ·) on (δp_y, δv_y, δθ_x)
  // for the positions and velocities (δv̇ = ∓ g δθ), +K for the angles.
  EXPECT_NEAR(K(kQ, kPx), -K(kP, kPy), kGainTol);
  EXPECT_NEAR(K(kQ, kVx), -K(kP, kVy), kGainTol);
  EXPECT_NEAR(K(kQ, kThy), K(kP, kThx), kGainTol);
}

TEST(TgElqrHoverGain, ClosedLoopPolesMatchChangLetovAndTheDocumentedRange) {
  // Chang–Letov (symmetric root locus) for each SISO channel, independent of the CARE solver:
  //   triple integrator, gain c = ±g:  λ³ − (q3/r) λ² + (q2 c²/r) λ − q1 c²/r = 0,  λ = s²,
  //   double integrator, gain b = −1/m: λ² − (q2 b²/r) λ + q1 b²/r = 0,
  //   single integrator: s = −√(q/r).
  const TgElqrParams params;
  const VehicleParams v = MamboParams();
  const TgElqrGains gains = TgElqrController(params, v).hover_gains();
  const double g = v.gravity, b = -1.0 / v.mass;
  const double q_pos = 1.0 / 4.0, q_vel = 1.0 / (100.0 * 100.0), q_ang = 1.0 / 4.0,
               r_rate = 1.0 / 4.0;
  std::vector<std::complex<double>> expected;
  for (int axis = 0; axis < 2; ++axis) {
    const auto s = StableRootsInSquare(
        {1.0, -q_ang / r_rate, q_vel * g * g / r_rate, -q_pos * g * g / r_rate});
    expected.insert(expected.end(), s.begin(), s.end());
  }
  const double qz1 = 1.0, qz2 = 1.0 / (2.4 * 2.4), r_thrust = 1.0 / (0.5 * 0.5);
  const auto sz = StableRootsInSquare({1.0, -qz2 * b * b / r_thrust, qz1 * b * b / r_thrust});
  expected.insert(expected.end(), sz.begin(), sz.end());
  expected.emplace_back(-1.0, 0.0);

  ASSERT_EQ(gains.closed_loop_poles.size(), 9);
  std::vector<bool> used(9, false);
  constexpr double kPoleTol = 1e-8;  // rad/s; eigenvalues of a well-separated 9×9 matrix
  for (const auto& e : expected) {
    int best = -1;
    double best_d = 1e300;
    for (int i = 0; i < 9; ++i) {
      const double d = std::abs(gains.closed_loop_poles[i] - e);
      if (!used[i] && d < best_d) best = i, best_d = d;
    }
    ASSERT_GE(best, 0);
    used[best] = true;
    EXPECT_LT(best_d, kPoleTol) << "expected pole " << e;
  }

  // Documented range (attitude.h, docs/design.md §5.2): real parts −1 … −2.59 rad/s, |s| ≤ 2.82 rad/s,
  // all in the open left half plane.
  EXPECT_TRUE(gains.stable);
  for (int i = 0; i < 9; ++i) {
    const std::complex<double> p = gains.closed_loop_poles[i];
    EXPECT_LE(p.real(), -1.0 + 1e-9);
    EXPECT_GE(p.real(), -2.60);
    EXPECT_LE(std::abs(p), 2.82);
  }
}

TEST(TgElqrHoverGain, HeadingRotationEqualsTheResolvedGainAtYaw) {
  // GIVEN hovers at several headings ψ (the model about R_z(ψ): δṗ = R_z(ψ) δv)
  for (const bool integral : {false, true}) {
    TgElqrParams params;
    params.integral_action = integral;
    const VehicleParams v = MamboParams();
    const TgElqrController c(params, v);
    const LqrWeights w = BrysonWeights(params);
    for (const double yaw : {0.4, 1.3, -2.0, M_PI}) {
      const DesignModel m =
          TgElqrDesignModel(params, v, Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitZ())),
                            Vector3d::Zero(), Vector3d::Zero());
      const LqrResult resolved = Lqr(m.A, m.B, w.Q, w.R);
      ASSERT_TRUE(resolved.care.success);
      // THEN K_ψ = K_0 · blockdiag(R_z(ψ)ᵀ, I, I [, R_z(ψ)ᵀ]) is the LQR gain at ψ
      EXPECT_LT((c.HoverGainAtYaw(yaw) - resolved.K).cwiseAbs().maxCoeff(), kGainTol)
          << "yaw " << yaw << " integral " << integral;
    }
  }
}

TEST(TgElqrHoverGain, HeadingRotationHasTheBitsOfTheEigenProduct) {
  // The heading rotation is written out entry by entry (it runs at every control step whose
  // heading differs from the last); it must give the bits of the Eigen expression it replaced,
  // K_0 · AngleAxisd(ψ, e_z).toRotationMatrix()ᵀ on the fixed-size 4×12 gain, or every TG-ELQR
  // run would change. Headings: exact zero, ±tiny (the ZYX yaw of a zero-yaw flatness attitude
  // is round-off of either sign), ordinary angles, ±π and beyond.
  for (const bool integral : {false, true}) {
    TgElqrParams params;
    params.integral_action = integral;
    const TgElqrController c(params, MamboParams());
    const int n = integral ? 12 : 9;
    Eigen::Matrix<double, 4, 12> K0 = Eigen::Matrix<double, 4, 12>::Zero();
    K0.leftCols(n) = c.hover_gains().K;
    std::vector<double> yaws{0.0, -0.0, 1e-300, -1e-300, 3e-17, -3e-17, 1e-9, -1e-9, 0.4, 1.3, -2.0,
                             M_PI, -M_PI, 7.5, 1e3};
    for (int k = 0; k < 200; ++k) yaws.push_back(-4.0 + 8.0 * k / 199.0 + 1e-7 * k);
    for (const double yaw : yaws) {
      const Matrix3d Rz_T = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix().transpose();
      Eigen::Matrix<double, 4, 12> expected = K0;
      expected.block<4, 3>(0, 0) = K0.block<4, 3>(0, 0) * Rz_T;
      if (integral) expected.block<4, 3>(0, 9) = K0.block<4, 3>(0, 9) * Rz_T;
      const Eigen::MatrixXd got = c.HoverGainAtYaw(yaw);
      ASSERT_EQ(got.cols(), n);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < 4; ++i) {
          // Bitwise: EXPECT_EQ on doubles would take −0 for +0.
          EXPECT_EQ(std::signbit(got(i, j)), std::signbit(expected(i, j))) << "yaw " << yaw << " (" << i << ", " << j << ")";
          EXPECT_EQ(got(i, j), expected(i, j)) << "yaw " << yaw << " (" << i << ", " << j << ")";
        }
    }
  }
}

TEST(TgElqrHoverGain, HeadingRotationNeedsEqualXyWeights) {
  // The rotation is exact only because Q is invariant under R_z (max x = max y). With unequal
  // x/y maxima the rotated K is no longer the optimal gain at ψ (it is the optimum for weights
  // that turn with the heading), which this test makes visible.
  TgElqrParams params;
  params.max_position_error = Vector3d(1.0, 3.0, 1.0);
  const VehicleParams v = MamboParams();
  const TgElqrController c(params, v);
  const LqrWeights w = BrysonWeights(params);
  const double yaw = 1.0;
  const DesignModel m =
      TgElqrDesignModel(params, v, Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitZ())),
                        Vector3d::Zero(), Vector3d::Zero());
  const LqrResult resolved = Lqr(m.A, m.B, w.Q, w.R);
  ASSERT_TRUE(resolved.care.success);
  EXPECT_GT((c.HoverGainAtYaw(yaw) - resolved.K).cwiseAbs().maxCoeff(), 1e-2);
}

State StateOnReference(const FlatState& s) {
  State x;
  x.p_I = s.p_I;
  x.v_I = s.v_I;
  x.q_IB = s.q_IB;
  x.w_B = s.w_B;
  return x;
}

TEST(TgElqrController, OnTheReferenceTheCommandIsTheFeedForward) {
  const VehicleParams v = MamboParams();
  const Allocator allocator(v, v);
  LemniscateParams lp;
  lp.frequency = 1.0;  // aggressive variant: tilt and rates well away from hover
  lp.yaw = 0.6;
  const LemniscateReference ref(lp);
  for (const Linearisation lin : {Linearisation::kHover, Linearisation::kReference}) {
    for (const bool integral : {false, true}) {
      TgElqrParams params;
      params.linearisation = lin;
      params.integral_action = integral;
      TgElqrController c(params, v);
      for (int k = 0; k < 40; ++k) {
        const double t = 0.3 + k * kTs;
        // GIVEN the vehicle exactly on the reference state (x̃ = 0)
        const FlatOutput f = ref.Evaluate(t);
        const FlatState s = FlatToState(f, v.mass, v.gravity);
        // WHEN the controller steps
        const Wrench out = c.Step(t, StateOnReference(s), f);
        const TgElqrStepInfo& info = c.last_step();
        // THEN u = u_ref = (F_ref, w_ref), the PD torque vanishes, and the allocator gets (F_ref, 0)
        EXPECT_LT(info.error_state.norm(), kAlgebraTol);
        EXPECT_NEAR(out.thrust, s.thrust, kAlgebraTol);
        EXPECT_LT((info.w_B_cmd - s.w_B).norm(), kAlgebraTol);
        EXPECT_LT(out.tau_B.norm(), kAlgebraTol);
        const Allocation a = allocator.Allocate(out);
        EXPECT_LT((a.motor_cmd - allocator.Allocate(Wrench{s.thrust, Vector3d::Zero()}).motor_cmd).norm(), 1e-9);
        EXPECT_FALSE(a.saturated);
      }
      EXPECT_EQ(c.position_integral(), Vector3d::Zero());
    }
  }
}

TEST(TgElqrController, HoverModeUsesTheRotatedGainOfTheReferenceHeading) {
  const VehicleParams v = MamboParams();
  TgElqrController hover_mode(TgElqrParams{}, v);
  TgElqrParams ref_params;
  ref_params.linearisation = Linearisation::kReference;
  TgElqrController reference_mode(ref_params, v);
  // GIVEN a hover reference at heading ψ = 2.2 rad and a displaced vehicle
  const HoverReference ref(Vector3d(0.0, 0.0, -1.0), 2.2);
  State x;
  x.p_I = Vector3d(0.2, -0.1, -0.9);
  x.q_IB = Quaterniond(Eigen::AngleAxisd(2.0, Vector3d::UnitZ()));
  hover_mode.Step(0.0, x, ref.Evaluate(0.0));
  reference_mode.Step(0.0, x, ref.Evaluate(0.0));
  // THEN hover mode uses K_0 T(ψ), and re-solving about the (hover) reference gives the same K
  EXPECT_LT((hover_mode.current_gain() - hover_mode.HoverGainAtYaw(2.2)).cwiseAbs().maxCoeff(),
            kAlgebraTol);
  EXPECT_TRUE(reference_mode.last_step().gain_updated);
  EXPECT_LT((reference_mode.current_gain() - hover_mode.current_gain()).cwiseAbs().maxCoeff(),
            kGainTol);
  // AND the commands agree
  EXPECT_LT((reference_mode.last_step().u - hover_mode.last_step().u).norm(), 1e-9);
}

TEST(TgElqrController, ReferenceModeResolvesEveryNSteps) {
  const VehicleParams v = MamboParams();
  TgElqrParams params;
  params.linearisation = Linearisation::kReference;
  params.relinearise_every = 4;
  TgElqrController c(params, v);
  const LemniscateReference ref(LemniscateParams{});
  std::vector<bool> updated;
  for (int k = 0; k < 9; ++k) {
    const double t = k * kTs;
    const FlatOutput f = ref.Evaluate(t);
    c.Step(t, StateOnReference(FlatToState(f, v.mass, v.gravity)), f);
    updated.push_back(c.last_step().gain_updated);
    EXPECT_FALSE(c.last_step().gain_update_failed);
  }
  EXPECT_EQ(updated, std::vector<bool>({true, false, false, false, true, false, false, false, true}));
  // The re-solved gain about the moving reference is the LQR of that reference's model.
  const FlatState s = FlatToState(ref.Evaluate(8 * kTs), v.mass, v.gravity);
  const DesignModel m = TgElqrDesignModel(params, v, s.q_IB, s.v_B, s.w_B);
  const LqrWeights w = BrysonWeights(params);
  EXPECT_LT((c.current_gain() - Lqr(m.A, m.B, w.Q, w.R).K).cwiseAbs().maxCoeff(), kGainTol);
}

TEST(TgElqrController, FeedbackSignsReduceErrors) {
  // GIVEN a hover reference and the vehicle 0.3 m too low (NED: δp_z > 0) and 0.2 m north of it
  const VehicleParams v = MamboParams();
  TgElqrController c(TgElqrParams{}, v);
  const HoverReference ref(Vector3d(0.0, 0.0, -1.0), 0.0);
  State x;
  x.p_I = Vector3d(0.2, 0.0, -0.7);
  c.Step(0.0, x, ref.Evaluate(0.0));
  const TgElqrStepInfo& info = c.last_step();
  // THEN thrust rises above the weight, and the pitch-rate command pitches the nose up (q > 0:
  // the thrust direction −z_B tilts towards −x, accelerating south, δv̇_x = −g δθ_y)
  EXPECT_GT(info.u[kF], v.mass * v.gravity);
  EXPECT_GT(info.w_B_cmd.y(), 0.0);
  EXPECT_NEAR(info.w_B_cmd.x(), 0.0, kAlgebraTol);
}

TEST(TgElqrIntegral, ClampsAndResetClears) {
  const VehicleParams v = MamboParams();
  TgElqrParams params;
  params.integral_action = true;
  params.integral_limit = Vector3d(0.05, 0.05, 0.05);
  TgElqrController c(params, v);
  ASSERT_EQ(c.hover_gains().K.cols(), 12);
  EXPECT_TRUE(c.hover_gains().stable);
  const HoverReference ref(Vector3d(0.0, 0.0, -1.0), 0.0);
  // GIVEN a constant small position error (no motor saturation)
  State x;
  x.p_I = Vector3d(0.02, -0.01, -0.99);
  const Vector3d dp = x.p_I - Vector3d(0.0, 0.0, -1.0);
  // WHEN stepping at Ts for 10 steps: the first step has Δt = 0, the next 9 add Ts δp each
  const Allocator allocator(v, v);
  for (int k = 0; k < 10; ++k) {
    const Allocation a = allocator.Allocate(c.Step(k * kTs, x, ref.Evaluate(k * kTs)));
    EXPECT_FALSE(a.saturated);
    c.Allocated(a);
  }
  EXPECT_LT((c.position_integral() - 9 * kTs * dp).norm(), kAlgebraTol);
  EXPECT_LT((c.last_step().error_state.tail<3>() - c.position_integral()).norm(), kAlgebraTol);
  // THEN after long enough the integral sits at the clamp, with the sign of the error
  for (int k = 10; k < 2000; ++k) c.Step(k * kTs, x, ref.Evaluate(k * kTs));
  EXPECT_LT((c.position_integral() - Vector3d(0.05, -0.05, 0.05)).norm(), kAlgebraTol);
  // AND Reset() clears it; the next step after a reset integrates nothing (Δt = 0)
  c.Reset();
  EXPECT_EQ(c.position_integral(), Vector3d::Zero());
  c.Step(100.0, x, ref.Evaluate(100.0));
  EXPECT_EQ(c.position_integral(), Vector3d::Zero());
}

TEST(TgElqrIntegral, ConditionalIntegrationFreezesWhileSaturated) {
  const VehicleParams v = MamboParams();
  const HoverReference ref(Vector3d(0.0, 0.0, -1.0), 0.0);
  // GIVEN a vehicle 5 m below the reference: the thrust demand saturates every motor
  State x;
  x.p_I = Vector3d(0.0, 0.0, 4.0);
  for (const bool conditional : {true, false}) {
    TgElqrParams params;
    params.integral_action = true;
    params.conditional_integration = conditional;
    params.integral_limit = Vector3d(2.0, 2.0, 2.0);
    TgElqrController c(params, v);
    // WHEN each step's commands go through the allocator and its report back to the controller
    const Allocator allocator(v, v);
    for (int k = 0; k < 50; ++k) {
      const Allocation a = allocator.Allocate(c.Step(k * kTs, x, ref.Evaluate(k * kTs)));
      EXPECT_TRUE(a.saturated) << k;
      c.Allocated(a);
    }
    if (conditional) {
      // THEN ξ_z never grows: the first step has Δt = 0 and saturates, every later increment
      // would grow |ξ_z| while saturated
      EXPECT_EQ(c.position_integral().z(), 0.0);
    } else {
      // (without it, ξ_z winds up over the 49 steps with Δt = Ts)
      EXPECT_NEAR(c.position_integral().z(), 49 * kTs * 5.0, kAlgebraTol);
    }
  }
}

TEST(TgElqrAttitudeTarget, IntegratedTargetStartsAtTheReferenceAndFollowsTheRateCommand) {
  const VehicleParams v = MamboParams();
  const LemniscateReference ref(LemniscateParams{});
  for (const IntegratedTargetStart start :
       {IntegratedTargetStart::kReference, IntegratedTargetStart::kMeasured}) {
    TgElqrParams params;
    params.attitude_target = AttitudeTarget::kIntegrated;
    params.integrated_target_start = start;
    TgElqrController c(params, v);
    // GIVEN a vehicle off the reference (position, attitude)
    const FlatOutput f0 = ref.Evaluate(0.0);
    State x = StateOnReference(FlatToState(f0, v.mass, v.gravity));
    x.p_I += Vector3d(0.1, -0.1, 0.05);
    x.q_IB = x.q_IB * Exp(Vector3d(0.05, -0.03, 0.02));
    c.Step(0.0, x, f0);
    const Quaterniond first_target = c.last_step().q_IB_target;
    const Quaterniond expected_start =
        start == IntegratedTargetStart::kReference ? c.last_step().reference.q_IB : x.q_IB;
    // THEN the first target is q_ref(0) or the measured attitude
    EXPECT_LT(Minus(first_target, expected_start).norm(), kAlgebraTol);
    // AND the next one is the first advanced by the held rate command over Ts
    const Vector3d w_cmd = c.last_step().w_B_cmd;
    c.Step(kTs, x, ref.Evaluate(kTs));
    EXPECT_LT(Minus(c.last_step().q_IB_target, first_target * Exp(w_cmd * kTs)).norm(),
              kAlgebraTol);
    // AND Reset() restarts it
    c.Reset();
    c.Step(0.0, x, f0);
    EXPECT_LT(Minus(c.last_step().q_IB_target, expected_start).norm(), kAlgebraTol);
  }
}

TEST(TgElqrAttitudeTarget, IntegratedTargetTracksTheReferenceOnTheReference) {
  // On the reference w_cmd = w_ref, so the integrated target follows q_ref up to the O(Ts²)
  // per-step error of holding w over Ts: over 5 s of the lemniscate (|ẇ_ref| ≲ 0.2 rad/s²) that
  // is ≲ 1000 · ½ · 0.2 · Ts² = 2.5e-3 rad.
  const VehicleParams v = MamboParams();
  const LemniscateReference ref(LemniscateParams{});
  TgElqrParams params;
  params.attitude_target = AttitudeTarget::kIntegrated;
  TgElqrController c(params, v);
  double max_err = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * kTs;
    const FlatOutput f = ref.Evaluate(t);
    const FlatState s = FlatToState(f, v.mass, v.gravity);
    c.Step(t, StateOnReference(s), f);
    max_err = std::max(max_err, Minus(c.last_step().q_IB_target, s.q_IB).norm());
  }
  constexpr double kHoldDriftTol = 2.5e-3;  // rad, bound above
  EXPECT_LT(max_err, kHoldDriftTol);
}

TEST(TgElqrController, UsesItsOwnVehicleModel) {
  // GIVEN a controller whose model is 10 % heavier than the Mambo
  VehicleParams v = MamboParams();
  v.mass *= 1.1;
  TgElqrController c(TgElqrParams{}, v);
  const HoverReference ref(Vector3d(0.0, 0.0, -1.0), 0.0);
  State x;
  x.p_I = Vector3d(0.0, 0.0, -1.0);
  const Wrench out = c.Step(0.0, x, ref.Evaluate(0.0));
  // THEN its feed-forward thrust is its own model's weight
  EXPECT_NEAR(out.thrust, v.mass * v.gravity, kAlgebraTol);
}

TEST(TgElqrController, FlatnessErrorPropagatesAndLeavesStateIntact) {
  const VehicleParams v = MamboParams();
  TgElqrParams params;
  params.integral_action = true;
  TgElqrController c(params, v);
  const HoverReference ref(Vector3d(0.0, 0.0, -1.0), 0.0);
  State x;
  x.p_I = Vector3d(0.1, 0.0, -1.0);
  c.Step(0.0, x, ref.Evaluate(0.0));
  c.Step(kTs, x, ref.Evaluate(kTs));
  const Vector3d integral = c.position_integral();
  // GIVEN a reference commanding free fall
  FlatOutput free_fall = ref.Evaluate(2 * kTs);
  free_fall.a_I = v.gravity * Vector3d::UnitZ();
  // THEN Step throws FlatnessError and the integrator is untouched
  EXPECT_THROW(c.Step(2 * kTs, x, free_fall), FlatnessError);
  EXPECT_EQ(c.position_integral(), integral);
}

TEST(TgElqrController, RejectsInvalidParams) {
  const VehicleParams v = MamboParams();
  TgElqrParams p;
  p.relinearise_every = 0;
  EXPECT_THROW(TgElqrController(p, v), std::invalid_argument);
  p = TgElqrParams{};
  p.max_thrust = -1.0;
  EXPECT_THROW(TgElqrController(p, v), std::invalid_argument);
  p = TgElqrParams{};
  p.max_position_error.x() = 0.0;
  EXPECT_THROW(TgElqrController(p, v), std::invalid_argument);
  VehicleParams bad = v;
  bad.mass = 0.0;
  EXPECT_THROW(TgElqrController(TgElqrParams{}, bad), std::invalid_argument);
  EXPECT_EQ(TgElqrController(TgElqrParams{}, v).Name(), "tgelqr");
}

}  // namespace
}  // namespace mambosim
