// The fixed-size N_Vector against SUNDIALS' serial one with its fused operations enabled: every
// operation, on the same random inputs, gives the same bits, the special cases of a linear sum
// (coefficients 1, -1, a == b, a == -b) and aliased arguments included, at every length (2 n for
// n = 2 to 7 joints).
#include "rct/sim/fixed_nvector.hpp"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>

#include <cstring>
#include <random>
#include <vector>

namespace rct {
namespace {

// A fixed vector and a serial one, side by side, holding the same values.
struct Pair {
  N_Vector f, s;
};

class FixedNVector : public ::testing::TestWithParam<int> {
 protected:
  const int N = GetParam();
  void SetUp() override { ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0); }
  void TearDown() override {
    for (const Pair& p : made_) {
      N_VDestroy(p.f);
      N_VDestroy(p.s);
    }
    SUNContext_Free(&ctx_);
  }
  Pair make(bool with_zeros = false) {
    Pair p{new_fixed_vector(ctx_, N), N_VNew_Serial(N, ctx_)};
    EXPECT_NE(p.f, nullptr);
    EXPECT_EQ(N_VEnableFusedOps_Serial(p.s, SUNTRUE), 0);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int i = 0; i < N; ++i) {
      const double v = with_zeros && i % 3 == 0 ? 0.0 : u(rng_);
      N_VGetArrayPointer(p.f)[i] = N_VGetArrayPointer(p.s)[i] = v;
    }
    made_.push_back(p);
    return p;
  }
  void expect_same(const Pair& p, const char* what) const {
    EXPECT_EQ(std::memcmp(N_VGetArrayPointer(p.f), N_VGetArrayPointer(p.s), N * sizeof(double)), 0)
        << what;
  }
  static void expect_same(double a, double b, const char* what) {
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << what << ": " << a << " vs " << b;
  }
  SUNContext ctx_ = nullptr;
  std::mt19937_64 rng_{7};
  std::vector<Pair> made_;
};

TEST_P(FixedNVector, LinearSumInEveryCaseAndAliasing) {
  const double coefficients[] = {1.0, -1.0, 0.3, -0.3, 0.7, 0.0, 2.5e-3};
  for (double a : coefficients)
    for (double b : coefficients) {
      Pair x = make(), y = make(), z = make();
      N_VLinearSum(a, x.f, b, y.f, z.f);
      N_VLinearSum(a, x.s, b, y.s, z.s);
      expect_same(z, "z = a x + b y");
      N_VLinearSum(a, x.f, b, y.f, y.f);  // into y
      N_VLinearSum(a, x.s, b, y.s, y.s);
      expect_same(y, "y = a x + b y");
      N_VLinearSum(a, x.f, b, y.f, x.f);  // into x
      N_VLinearSum(a, x.s, b, y.s, x.s);
      expect_same(x, "x = a x + b y");
    }
}

TEST_P(FixedNVector, ElementwiseOperationsAndNorms) {
  Pair x = make(true), y = make(), w = make(), z = make(), id = make();
  for (double c : {1.0, -1.0, 0.37}) {
    N_VScale(c, x.f, z.f), N_VScale(c, x.s, z.s), expect_same(z, "scale");
    N_VScale(c, z.f, z.f), N_VScale(c, z.s, z.s), expect_same(z, "scale in place");
  }
  N_VConst(0.25, z.f), N_VConst(0.25, z.s), expect_same(z, "const");
  N_VProd(x.f, y.f, z.f), N_VProd(x.s, y.s, z.s), expect_same(z, "prod");
  N_VDiv(y.f, w.f, z.f), N_VDiv(y.s, w.s, z.s), expect_same(z, "div");
  N_VAbs(x.f, z.f), N_VAbs(x.s, z.s), expect_same(z, "abs");
  N_VInv(y.f, z.f), N_VInv(y.s, z.s), expect_same(z, "inv");
  N_VAddConst(x.f, -0.5, z.f), N_VAddConst(x.s, -0.5, z.s), expect_same(z, "addconst");
  N_VCompare(1.0, x.f, z.f), N_VCompare(1.0, x.s, z.s), expect_same(z, "compare");
  EXPECT_EQ(N_VInvTest(x.f, z.f), N_VInvTest(x.s, z.s));
  expect_same(z, "invtest");
  expect_same(N_VDotProd(x.f, y.f), N_VDotProd(x.s, y.s), "dotprod");
  expect_same(N_VMaxNorm(x.f), N_VMaxNorm(x.s), "maxnorm");
  expect_same(N_VWrmsNorm(x.f, w.f), N_VWrmsNorm(x.s, w.s), "wrmsnorm");
  expect_same(N_VWrmsNormMask(x.f, w.f, id.f), N_VWrmsNormMask(x.s, w.s, id.s), "wrmsnormmask");
  expect_same(N_VMin(x.f), N_VMin(x.s), "min");
  expect_same(N_VWL2Norm(x.f, w.f), N_VWL2Norm(x.s, w.s), "wl2norm");
  expect_same(N_VL1Norm(x.f), N_VL1Norm(x.s), "l1norm");
  expect_same(N_VMinQuotient(y.f, x.f), N_VMinQuotient(y.s, x.s), "minquotient");
  for (int i = 0; i < N; ++i)  // constraints 0, +-1, +-2 in turn
    N_VGetArrayPointer(id.f)[i] = N_VGetArrayPointer(id.s)[i] = double(i % 5) - 2.0;
  EXPECT_EQ(N_VConstrMask(id.f, x.f, z.f), N_VConstrMask(id.s, x.s, z.s));
  expect_same(z, "constrmask");
  EXPECT_EQ(N_VGetLength(x.f), N);
}

TEST_P(FixedNVector, FusedAndArrayOperationsWithAliasing) {
  for (int nvec : {1, 2, 3, 5}) {
    std::vector<Pair> X, Y;
    std::vector<double> c;
    for (int i = 0; i < nvec; ++i) {
      X.push_back(make());
      Y.push_back(make());
      c.push_back(i == 0 ? 1.0 : 0.1 * (i + 1));
    }
    const auto fs = [](const std::vector<Pair>& v) {
      std::vector<N_Vector> r;
      for (const Pair& p : v) r.push_back(p.f);
      return r;
    };
    const auto ss = [](const std::vector<Pair>& v) {
      std::vector<N_Vector> r;
      for (const Pair& p : v) r.push_back(p.s);
      return r;
    };
    std::vector<N_Vector> Xf = fs(X), Xs = ss(X), Yf = fs(Y), Ys = ss(Y);
    Pair z = make();
    ASSERT_EQ(N_VLinearCombination(nvec, c.data(), Xf.data(), z.f), 0);
    ASSERT_EQ(N_VLinearCombination(nvec, c.data(), Xs.data(), z.s), 0);
    expect_same(z, "linear combination");
    for (double c0 : {1.0, 0.6}) {  // into X[0], with c[0] 1 and not
      c[0] = c0;
      ASSERT_EQ(N_VLinearCombination(nvec, c.data(), Xf.data(), X[0].f), 0);
      ASSERT_EQ(N_VLinearCombination(nvec, c.data(), Xs.data(), X[0].s), 0);
      expect_same(X[0], "linear combination into X[0]");
    }
    Pair x = make();
    std::vector<Pair> Z;
    for (int i = 0; i < nvec; ++i) Z.push_back(make());
    std::vector<N_Vector> Zf = fs(Z), Zs = ss(Z);
    ASSERT_EQ(N_VScaleAddMulti(nvec, c.data(), x.f, Yf.data(), Zf.data()), 0);
    ASSERT_EQ(N_VScaleAddMulti(nvec, c.data(), x.s, Ys.data(), Zs.data()), 0);
    for (const Pair& p : Z) expect_same(p, "scale add multi");
    ASSERT_EQ(N_VScaleAddMulti(nvec, c.data(), x.f, Yf.data(), Yf.data()), 0);
    ASSERT_EQ(N_VScaleAddMulti(nvec, c.data(), x.s, Ys.data(), Ys.data()), 0);
    for (const Pair& p : Y) expect_same(p, "scale add multi in place");
    ASSERT_EQ(N_VScaleVectorArray(nvec, c.data(), Xf.data(), Zf.data()), 0);
    ASSERT_EQ(N_VScaleVectorArray(nvec, c.data(), Xs.data(), Zs.data()), 0);
    for (const Pair& p : Z) expect_same(p, "scale vector array");
    ASSERT_EQ(N_VScaleVectorArray(nvec, c.data(), Xf.data(), Xf.data()), 0);
    ASSERT_EQ(N_VScaleVectorArray(nvec, c.data(), Xs.data(), Xs.data()), 0);
    for (const Pair& p : X) expect_same(p, "scale vector array in place");
    ASSERT_EQ(N_VConstVectorArray(nvec, -2.0, Zf.data()), 0);
    ASSERT_EQ(N_VConstVectorArray(nvec, -2.0, Zs.data()), 0);
    for (const Pair& p : Z) expect_same(p, "const vector array");
    std::vector<double> df(static_cast<std::size_t>(nvec)), ds(static_cast<std::size_t>(nvec));
    ASSERT_EQ(N_VDotProdMulti(nvec, x.f, Yf.data(), df.data()), 0);
    ASSERT_EQ(N_VDotProdMulti(nvec, x.s, Ys.data(), ds.data()), 0);
    for (int i = 0; i < nvec; ++i)
      expect_same(df[std::size_t(i)], ds[std::size_t(i)], "dotprodmulti");
  }
}

TEST_P(FixedNVector, ClonesHoldTheirOwnDoubles) {
  const Pair x = make();
  N_Vector c = N_VClone(x.f);
  ASSERT_NE(c, nullptr);
  EXPECT_NE(N_VGetArrayPointer(c), N_VGetArrayPointer(x.f));
  N_VScale(2.0, x.f, c);
  EXPECT_EQ(N_VGetArrayPointer(c)[3], 2.0 * N_VGetArrayPointer(x.f)[3]);
  EXPECT_EQ(N_VGetVectorID(c), SUNDIALS_NVEC_CUSTOM);
  N_VDestroy(c);
  N_Vector e = N_VCloneEmpty(x.f);
  EXPECT_EQ(N_VGetArrayPointer(e), nullptr);
  N_VDestroy(e);
}

INSTANTIATE_TEST_SUITE_P(EveryJointCount, FixedNVector, ::testing::Values(4, 6, 8, 10, 12, 14));

TEST(FixedNVectorLength, IsTwiceAJointCountOfTwoToSeven) {
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  for (const int length : {0, 2, 3, 5, 16})
    EXPECT_EQ(new_fixed_vector(ctx, length), nullptr) << length;
  SUNContext_Free(&ctx);
}

}  // namespace
}  // namespace rct
