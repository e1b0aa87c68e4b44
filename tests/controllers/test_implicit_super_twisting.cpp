// The implicit super-twisting step: residual of z + a φ1(z) + b φ2(z) = w, the exact zero inside
// the set-valued band, monotonicity, and oddness for the corrected φ2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "uchosma/controllers/implicit_super_twisting.hpp"

namespace uchosma {
namespace {

double lhs(const SuperTwistingGains& g, double a, double b, double z) {
  return z + a * phi1(g, z) + b * phi2(g, z);
}

TEST(ImplicitSuperTwisting, SolvesTheEquationOverManyScales) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    SuperTwistingGains g;
    g.mu1 = std::pow(10.0, u(rng));
    g.mu2 = std::pow(10.0, u(rng));
    const double h = std::pow(10.0, -2.0 + 2.0 * u(rng));  // 1e-4 .. 1
    const double a = h * std::pow(10.0, 1.5 * u(rng));
    const double b = h * h * std::pow(10.0, 1.5 * u(rng));
    const double w = std::copysign(std::pow(10.0, 6.0 * u(rng)), u(rng));  // 1e-6 .. 1e6
    const auto s = solve_implicit_super_twisting(g, a, b, w);
    if (std::abs(w) <= 0.5 * b * g.mu1 * g.mu1) {
      EXPECT_EQ(s.z, 0.0);
      EXPECT_NEAR(b * s.phi2, w, 1e-15 * std::abs(w) + 1e-300);
    } else {
      ASSERT_NE(s.z, 0.0);
      EXPECT_EQ(std::signbit(s.z), std::signbit(w));
      EXPECT_NEAR(lhs(g, a, b, s.z), w, 1e-11 * std::abs(w)) << "w=" << w << " a=" << a << " b=" << b;
      EXPECT_DOUBLE_EQ(s.phi2, phi2(g, s.z));
    }
  }
}

TEST(ImplicitSuperTwisting, ExactZeroInsideTheBandAndItsEdge) {
  SuperTwistingGains g{.lambda1 = 3.0, .lambda2 = 4.0, .mu1 = 2.0, .mu2 = 1.0};
  const double b = 1e-4;
  const double band = 0.5 * b * g.mu1 * g.mu1;  // 2e-4
  EXPECT_EQ(solve_implicit_super_twisting(g, 1e-2, b, band).z, 0.0);
  EXPECT_EQ(solve_implicit_super_twisting(g, 1e-2, b, -band).z, 0.0);
  EXPECT_GT(solve_implicit_super_twisting(g, 1e-2, b, band * (1 + 1e-9)).z, 0.0);
  EXPECT_LT(solve_implicit_super_twisting(g, 1e-2, b, -band * (1 + 1e-9)).z, 0.0);
}

TEST(ImplicitSuperTwisting, MonotoneAndOddForTheCorrectedForm) {
  SuperTwistingGains g{.lambda1 = 1.0, .lambda2 = 1.0, .mu1 = 1.0, .mu2 = 3.0};
  double prev = -INFINITY;
  for (double w = -1e3; w <= 1e3; w += 0.37) {
    const double z = solve_implicit_super_twisting(g, 0.01, 1e-4, w).z;
    EXPECT_GE(z, prev);
    prev = z;
    EXPECT_DOUBLE_EQ(solve_implicit_super_twisting(g, 0.01, 1e-4, -w).z, -z);
  }
}

TEST(ImplicitSuperTwisting, StandardSuperTwistingHasAClosedForm) {
  // μ1 = 1, μ2 = 0: z + a ⌈z⌋^{1/2} + b/2 sign z = w, so for w > b/2, √z solves
  // r² + a r − (w − b/2) = 0: r = (−a + √(a² + 4(w − b/2)))/2.
  SuperTwistingGains g{.lambda1 = 1.5, .lambda2 = 1.1, .mu1 = 1.0, .mu2 = 0.0};
  const double a = 0.3, b = 0.02;
  for (double w : {0.011, 0.5, 3.0, 1e4}) {
    const double r = (-a + std::sqrt(a * a + 4.0 * (w - 0.5 * b))) / 2.0;
    EXPECT_NEAR(solve_implicit_super_twisting(g, a, b, w).z, r * r, 1e-12 * r * r);
  }
}

// √z of the standard algorithm from the stable form of the quadratic's root, r = 2C/(a + √(a² + 4C)),
// C = |w| − b/2 (no cancellation for tiny r).
double closed_form_root(double a, double b, double w) {
  const double C = std::abs(w) - 0.5 * b;
  return 2.0 * C / (a + std::sqrt(a * a + 4.0 * C));
}

// A tiny root (σ far below 1): the solve is as accurate relative to r as for r near 1 (an absolute
// stopping tolerance of 1e-15 on r left a relative error of up to ~1e-6 at r = 1e-12).
TEST(ImplicitSuperTwisting, TinyRootsAreAccurateRelativeToTheirSize) {
  SuperTwistingGains g{.lambda1 = 1.0, .lambda2 = 1.0, .mu1 = 1.0, .mu2 = 0.0};
  const double a = 1e-3, b = 1e-30;
  for (double r_true : {1e-6, 1e-9, 1e-12, 3e-14, 1e-15}) {
    const double w = r_true * r_true + a * r_true + 0.5 * b;
    const double r_ref = closed_form_root(a, b, w);
    const double r = std::sqrt(solve_implicit_super_twisting(g, a, b, w).z);
    EXPECT_NEAR(r, r_ref, 8e-16 * r_ref) << "root " << r_true;
  }
}

// A root the iteration lands on exactly is kept: q(1/2) = 1/4 + 1/2 + 1/2 = 5/4 exactly for a = b =
// μ1 = 1, μ2 = 0, so w = 5/4 must give z = 1/4 to the bit.
TEST(ImplicitSuperTwisting, AnExactRootIsKept) {
  SuperTwistingGains g{.lambda1 = 1.0, .lambda2 = 1.0, .mu1 = 1.0, .mu2 = 0.0};
  EXPECT_EQ(solve_implicit_super_twisting(g, 1.0, 1.0, 1.25).z, 0.25);
  EXPECT_EQ(solve_implicit_super_twisting(g, 1.0, 1.0, -1.25).z, -0.25);
  // r = 1: q = 1 + 1 + 1/2.
  EXPECT_EQ(solve_implicit_super_twisting(g, 1.0, 1.0, 2.5).z, 1.0);
}

// Just above the band, |w| = b μ1²/2 + e with e ≪ |w|: the root must solve the equation to the
// accuracy of e, not of |w| (the jump b μ1²/2 is kept out of the residuals). Between the jump and
// twice it, e = |w| − b μ1²/2 is exact in floating point (Sterbenz), so the residual of
// p(z) = z + a φ1(z) + b (φ2(z) − μ1²/2) = e is computed here without that cancellation.
TEST(ImplicitSuperTwisting, NearTheBandTheRootIsAccurateRelativeToTheExcess) {
  for (const SuperTwistingGains g : {SuperTwistingGains{.lambda1 = 4.4, .lambda2 = 3.0, .mu1 = 2.0, .mu2 = 4.0},
                                     SuperTwistingGains{.lambda1 = 1.0, .lambda2 = 8.0, .mu1 = 1.0, .mu2 = 0.5}}) {
    const double h = 1e-4, a = h * g.lambda1, b = h * h * g.lambda2, jump = 0.5 * b * g.mu1 * g.mu1;
    for (double rel : {1e-1, 1e-3, 1e-6, 1e-9, 1e-12}) {
      for (double sign : {1.0, -1.0}) {
        const double w = sign * jump * (1.0 + rel);
        const double e = std::abs(w) - jump;
        const double z = std::abs(solve_implicit_super_twisting(g, a, b, w).z);
        ASSERT_GT(z, 0.0);
        const double r = std::sqrt(z);
        const double p = z + a * (g.mu1 * r + g.mu2 * z * r) + b * (2.0 * g.mu1 * g.mu2 * z + 1.5 * g.mu2 * g.mu2 * z * z);
        EXPECT_NEAR(p, e, 1e-13 * e) << "rel " << rel;
      }
    }
  }
}

// A Newton step below half an ulp of r rounds to r itself. Deciding convergence on the bracketed
// step instead took the bracket's midpoint there and bisected from 0: up to ~30 iterations, on
// about 9 % of the calls of a super-twisting run with the robot arm's gains. Every call must
// now converge quickly, to a root that solves the equation, over the states such a run visits
// (the closed loop σ' = −λ1 φ1(σ) + v + F, v' = −λ2 φ2(σ) stepped implicitly, F a sinusoid
// larger than Theorem 1 allows, so it never settles on σ = 0).
TEST(ImplicitSuperTwisting, ConvergesInFewIterationsAlongARun) {
  const SuperTwistingGains g{.lambda1 = 4.4, .lambda2 = 3.0, .mu1 = 1.0, .mu2 = 1.0};
  const double h = 1e-4, a = h * g.lambda1, b = h * h * g.lambda2;
  for (double sigma0 : {1e-3, 1.0, 1e4}) {
    double sigma = sigma0, v = 0.0;
    int worst = 0;
    long nonzero = 0;
    for (long k = 0; k < 50000; ++k) {
      const double F = 8.0 * std::sin(3.0 * k * h);
      const double w = sigma + h * (v + F);
      const auto s = solve_implicit_super_twisting(g, a, b, w);
      if (s.z != 0.0) {
        ++nonzero;
        worst = std::max(worst, s.iterations);
        ASSERT_NEAR(lhs(g, a, b, s.z), w, 1e-13 * std::abs(w)) << "k=" << k << " w=" << w;
      }
      double vchain = 0.0, v_next = 0.0;
      sta_implicit_step(g.law(), h, sigma, v, F, 0.0, &vchain, &v_next);
      EXPECT_EQ(v_next, s.z == 0.0 ? -sigma / h - F : v - h * g.lambda2 * s.phi2);
      sigma = s.z;
      v = v_next;
    }
    EXPECT_GT(nonzero, 40000) << "the run should stay off sigma = 0";
    EXPECT_LE(worst, 4) << "from sigma0 = " << sigma0;
  }
}

}  // namespace
}  // namespace uchosma
