// The optimised N_Vector kernels compute exactly what SUNDIALS' serial ones do.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/integrate/fast_nvector.h>

namespace mambosim {
namespace {

// Every length the kernels special-case (17: the state with motor lag, 13: without) and others.
class FastNVector : public ::testing::TestWithParam<sunindextype> {
 protected:
  const sunindextype kN = GetParam();
  // Same operations, same order of summation for reductions of ≤ 40 terms: agreement to a few ulp.
  static constexpr double kTol = 1e-13;

  void SetUp() override {
    SUNContext_Create(nullptr, &ctx_);
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int k = 0; k < 4; ++k) {
      ref_.push_back(N_VNew_Serial(kN, ctx_));
      fast_.push_back(N_VNew_Serial(kN, ctx_));
      N_VEnableFusedOps_Serial(ref_.back(), SUNTRUE);
      N_VEnableFusedOps_Serial(fast_.back(), SUNTRUE);
      InstallFastSerialOps(fast_.back());
      for (sunindextype i = 0; i < kN; ++i) {
        const double v = (k == 3 && i % 5 == 0) ? 0.0 : u(rng);  // vector 3 has zeros (InvTest)
        NV_Ith_S(ref_.back(), i) = v;
        NV_Ith_S(fast_.back(), i) = v;
      }
    }
  }
  void TearDown() override {
    for (N_Vector v : ref_) N_VDestroy(v);
    for (N_Vector v : fast_) N_VDestroy(v);
    SUNContext_Free(&ctx_);
  }
  void ExpectSame(int k) {
    for (sunindextype i = 0; i < kN; ++i) EXPECT_NEAR(NV_Ith_S(ref_[k], i), NV_Ith_S(fast_[k], i), kTol) << i;
  }
  // Apply the same operation to both sets, then compare output vector `out`.
  template <class F>
  void Both(F&& f, int out) {
    f(ref_);
    f(fast_);
    ExpectSame(out);
  }

  SUNContext ctx_ = nullptr;
  std::vector<N_Vector> ref_, fast_;
};

TEST_P(FastNVector, ElementwiseOperations) {
  Both([](auto& v) { N_VLinearSum(0.7, v[0], -1.3, v[1], v[2]); }, 2);
  Both([](auto& v) { N_VLinearSum(1.0, v[0], 1.0, v[1], v[0]); }, 0);  // aliased
  Both([](auto& v) { N_VProd(v[0], v[1], v[2]); }, 2);
  Both([](auto& v) { N_VDiv(v[0], v[1], v[2]); }, 2);
  Both([](auto& v) { N_VScale(-2.5, v[1], v[1]); }, 1);
  Both([](auto& v) { N_VAbs(v[0], v[2]); }, 2);
  Both([](auto& v) { N_VInv(v[1], v[2]); }, 2);
  Both([](auto& v) { N_VAddConst(v[0], 0.25, v[2]); }, 2);
  Both([](auto& v) { N_VCompare(0.5, v[0], v[2]); }, 2);
  Both([](auto& v) { N_VConst(3.0, v[2]); }, 2);
}

TEST_P(FastNVector, Reductions) {
  EXPECT_NEAR(N_VDotProd(ref_[0], ref_[1]), N_VDotProd(fast_[0], fast_[1]), kTol);
  EXPECT_NEAR(N_VMaxNorm(ref_[0]), N_VMaxNorm(fast_[0]), kTol);
  EXPECT_NEAR(N_VWrmsNorm(ref_[0], ref_[1]), N_VWrmsNorm(fast_[0], fast_[1]), kTol);
  EXPECT_NEAR(N_VWrmsNormMask(ref_[0], ref_[1], ref_[2]), N_VWrmsNormMask(fast_[0], fast_[1], fast_[2]), kTol);
  EXPECT_NEAR(N_VMin(ref_[0]), N_VMin(fast_[0]), kTol);
  EXPECT_NEAR(N_VWL2Norm(ref_[0], ref_[1]), N_VWL2Norm(fast_[0], fast_[1]), kTol);
  EXPECT_NEAR(N_VL1Norm(ref_[0]), N_VL1Norm(fast_[0]), kTol);
  EXPECT_NEAR(N_VWSqrSumLocal(ref_[0], ref_[1]), N_VWSqrSumLocal(fast_[0], fast_[1]), kTol);
  EXPECT_EQ(N_VInvTest(ref_[3], ref_[2]), N_VInvTest(fast_[3], fast_[2]));
  EXPECT_EQ(N_VInvTest(fast_[3], fast_[2]), SUNFALSE);
  EXPECT_EQ(N_VInvTest(ref_[0], ref_[2]), N_VInvTest(fast_[0], fast_[2]));
  ExpectSame(2);
}

TEST_P(FastNVector, FusedAndArrayOperations) {
  double c[3] = {0.5, -1.5, 2.0};
  Both([&](auto& v) { N_Vector X[3] = {v[2], v[0], v[1]}; N_VLinearCombination(3, c, X, v[2]); }, 2);  // z aliases X[0]
  Both([&](auto& v) { N_Vector Y[2] = {v[1], v[2]}, Z[2] = {v[1], v[3]}; N_VScaleAddMulti(2, c, v[0], Y, Z); }, 3);
  ExpectSame(1);
  Both([&](auto& v) { N_Vector X[2] = {v[0], v[1]}, Y[2] = {v[2], v[3]}, Z[2] = {v[2], v[3]}; N_VLinearSumVectorArray(2, 0.3, X, -0.7, Y, Z); }, 2);
  ExpectSame(3);
  Both([&](auto& v) { N_Vector X[2] = {v[0], v[1]}, Z[2] = {v[2], v[3]}; N_VScaleVectorArray(2, c, X, Z); }, 2);
  ExpectSame(3);
  double r_ref[2], r_fast[2];
  {
    N_Vector X[2] = {ref_[0], ref_[1]}, W[2] = {ref_[2], ref_[3]};
    N_VWrmsNormVectorArray(2, X, W, r_ref);
  }
  {
    N_Vector X[2] = {fast_[0], fast_[1]}, W[2] = {fast_[2], fast_[3]};
    N_VWrmsNormVectorArray(2, X, W, r_fast);
  }
  EXPECT_NEAR(r_ref[0], r_fast[0], kTol);
  EXPECT_NEAR(r_ref[1], r_fast[1], kTol);
  Both([&](auto& v) {
    N_Vector X0[2] = {v[0], v[1]}, X1[2] = {v[1], v[2]};
    N_Vector* X[2] = {X0, X1};
    N_Vector Z[2] = {v[3], v[2]};
    N_VLinearCombinationVectorArray(2, 2, c, X, Z);
  }, 3);
  ExpectSame(2);
  Both([&](auto& v) {
    N_Vector X[1] = {v[0]};
    N_Vector Y0[1] = {v[1]}, Y1[1] = {v[2]};
    N_Vector* Y[2] = {Y0, Y1};
    N_Vector Z0[1] = {v[3]}, Z1[1] = {v[2]};
    N_Vector* Z[2] = {Z0, Z1};
    N_VScaleAddMultiVectorArray(1, 2, c, X, Y, Z);
  }, 3);
  ExpectSame(2);
}

// The AVX build of the element-wise kernels gives the baseline build's bits: every output element
// is the same products and sums in the same order (no FMA), so EXPECT_EQ, not a tolerance. The
// inputs span 24 binades so that rounding happens in every element.
TEST_P(FastNVector, AvxKernelsGiveTheBaselineBits) {
  if (!AvxVectorKernelsAvailable()) GTEST_SKIP() << "this CPU (or OS) has no AVX";
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-2.0, 2.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  auto make = [&](VectorKernels kernels) {
    rng.seed(7);
    std::vector<N_Vector> v;
    for (int k = 0; k < 5; ++k) {
      v.push_back(N_VNew_Serial(kN, ctx_));
      N_VEnableFusedOps_Serial(v.back(), SUNTRUE);
      InstallFastSerialOps(v.back(), kernels);
      for (sunindextype i = 0; i < kN; ++i) NV_Ith_S(v.back(), i) = std::ldexp(mantissa(rng), exponent(rng));
    }
    return v;
  };
  std::vector<N_Vector> base = make(VectorKernels::kBaseline), avx = make(VectorKernels::kAvx);
  ASSERT_NE(base[0]->ops->nvlinearsum, avx[0]->ops->nvlinearsum);
  auto expect_identical = [&](int k) {
    for (sunindextype i = 0; i < kN; ++i) EXPECT_EQ(NV_Ith_S(base[k], i), NV_Ith_S(avx[k], i)) << "vector " << k << ", element " << i;
  };
  double c[4] = {0.3, -1.7, 2.0 / 3.0, 1e-3};
  for (auto* v : {&base, &avx}) {
    auto& w = *v;
    N_VLinearSum(0.7, w[0], -1.3, w[1], w[2]);
    N_VLinearSum(1.0 / 3.0, w[2], 1.0, w[1], w[2]);  // z aliases x
    N_VScale(-2.5 / 7.0, w[1], w[3]);
    N_Vector X[4] = {w[4], w[0], w[1], w[2]};
    N_VLinearCombination(4, c, X, w[4]);  // z aliases X[0]
    N_Vector Y[2] = {w[1], w[3]}, Z[2] = {w[1], w[3]};
    N_VScaleAddMulti(2, c, w[0], Y, Z);
    N_Vector S[2] = {w[0], w[2]};
    N_VScaleVectorArray(2, c, S, S);
  }
  for (int k = 0; k < 5; ++k) expect_identical(k);
  for (auto* v : {&base, &avx}) N_VConst(-0.1, (*v)[0]);
  expect_identical(0);
  for (N_Vector v : base) N_VDestroy(v);
  for (N_Vector v : avx) N_VDestroy(v);
}

// The one-pass error weights round like cvEwtSetSS' four passes (|y|, ·rtol, +atol, 1/·, here
// with SUNDIALS' own serial kernels), in either build: bit for bit.
TEST_P(FastNVector, ErrorWeightsRoundLikeCvodesFourPasses) {
  const double rtol = 1e-6, atol = 1e-8;  // integrator.rtol and .atol by default (docs/configuration.md)
  N_Vector y = ref_[0], scratch = ref_[2], expected = ref_[3], got = fast_[3];
  N_VAbs(y, scratch);
  N_VScale(rtol, scratch, scratch);
  N_VAddConst(scratch, atol, scratch);
  N_VInv(scratch, expected);
  std::vector<VectorKernels> builds = {VectorKernels::kBaseline};
  if (AvxVectorKernelsAvailable()) builds.push_back(VectorKernels::kAvx);
  for (VectorKernels build : builds) {
    N_VConst(0.0, got);
    ScalarToleranceErrorWeights(build)(rtol, atol, y, got);
    for (sunindextype i = 0; i < kN; ++i) EXPECT_EQ(NV_Ith_S(expected, i), NV_Ith_S(got, i)) << i;
  }
}

TEST_P(FastNVector, ClonesInheritTheKernels) {
  N_Vector clone = N_VClone(fast_[0]);
  EXPECT_EQ(clone->ops->nvlinearsum, fast_[0]->ops->nvlinearsum);
  EXPECT_NE(clone->ops->nvlinearsum, ref_[0]->ops->nvlinearsum);
  EXPECT_EQ(N_VGetVectorID(clone), SUNDIALS_NVEC_SERIAL);
  N_VDestroy(clone);
}

INSTANTIATE_TEST_SUITE_P(Lengths, FastNVector, ::testing::Values(17, 13, 5, 40),
                         [](const auto& length) { return "n" + std::to_string(length.param); });

}  // namespace
}  // namespace mambosim
