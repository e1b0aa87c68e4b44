// Lemma 1 tests of the verifier: it must find a counterexample by itself when λ1 ≫ λ2, report
// holds_in_tests for a conservative case, and the σ-subsystem must obey the exact time-scaling
// symmetry (λ1, λ2, Δ) → (cλ1, c²λ2, c²Δ), (σ0, Ξ0) → (σ0, cΞ0), t → t/c.
#include <gtest/gtest.h>

#include <cmath>

#include "sanitized_build.hpp"
#include "sim/simd_cpu.hpp"
#include "uchosma/theory/conditions.hpp"
#include "uchosma_verify/lemma1_test.hpp"

namespace uchosma::verifier {
namespace {

Lemma1Options quick(double Delta) {
  Lemma1Options o;
  o.Delta = Delta;
  // Under the sanitizers three decades and four directions: the same code paths, 1/5 of the runs.
  o.radii = testing::full_or_light<std::vector<double>>({1e-3, 1e-1, 1e1, 1e3, 1e5, 1e8}, {1e-1, 1e1, 1e3});
  o.directions = testing::full_or_light(6, 4);
  o.search_evaluations = testing::full_or_light(60, 20);
  return o;
}

TEST(Lemma1Test, FindsACounterexampleWhenLambda1IsMuchLargerThanLambda2) {
  // T_max = (6/2.5)(2.5/20)^4 + (2/20)(20/2.5)^{3/4} ≈ 0.476 s, but near σ = 0 the integrator
  // only decreases |Ξ| at the rate λ2 μ1²/2 − Δ = 0.25, so Ξ0 = 1 alone needs about 4 s.
  SuperTwistingGains g{.lambda1 = 20.0, .lambda2 = 2.5, .mu1 = 1.0, .mu2 = 1.0};
  const Lemma1Result r = test_lemma1(g, quick(1.0));
  EXPECT_EQ(r.verdict, Lemma1Verdict::violated);
  EXPECT_NEAR(r.tmax, lemma1_tmax(20.0, 2.5), 1e-12);
  EXPECT_GT(r.max_time, 3.0);
  EXPECT_GT(r.max_time, 5.0 * r.tmax);
  // The witness is reproducible: the same run gives the same time.
  const SigmaRun again = simulate_sigma_subsystem(g, r.witness.z0, r.witness.perturbation, r.run);
  EXPECT_DOUBLE_EQ(again.time, r.witness.time);
}

TEST(Lemma1Test, HoldsInTestsForAConservativeCase) {
  // λ2 ≫ λ1 makes the first term of T_max huge: (6/8)(8/2)^4 = 192 s.
  SuperTwistingGains g{.lambda1 = 2.0, .lambda2 = 8.0, .mu1 = 1.0, .mu2 = 1.0};
  const Lemma1Result r = test_lemma1(g, quick(1.0));
  EXPECT_EQ(r.verdict, Lemma1Verdict::holds_in_tests);
  EXPECT_GT(r.tmax, 190.0);
  EXPECT_LT(r.max_time, r.tmax);
  EXPECT_EQ(r.not_converged, 0);
  EXPECT_GT(r.grid_runs, 0);
  EXPECT_GT(r.search_runs, 0);
}

TEST(Lemma1Test, TimeScalingSymmetryIsExactAndTmaxBreaksIt) {
  SuperTwistingGains g{.lambda1 = 4.4, .lambda2 = 3.0, .mu1 = 2.0, .mu2 = 4.0};
  Lemma1Options o = quick(1.0);
  o.search_evaluations = 0;
  o.radii = {1.0};
  // c = 2 scales every quantity of the discrete scheme by a power of two, so the scaled run is
  // the same run bit for bit: the times agree exactly.
  o.scaling_factor = 2.0;
  const Lemma1Result r = test_lemma1(g, o);
  ASSERT_GT(r.scaling.time, 0.0);
  EXPECT_EQ(r.scaling.time_scaled, r.scaling.time / 2.0);
  // c = 3: rounding may move the snap to zero by a step or two, no more.
  o.scaling_factor = 3.0;
  const Lemma1Result r3 = test_lemma1(g, o);
  EXPECT_LT(r3.scaling.relative_error, 3.0 * r3.run.step / r3.scaling.time);
  // A time bound would scale by 1/c; T_max's first term scales by c², its second by 1/c.
  EXPECT_GT(std::abs(r3.scaling.tmax_scaled - r3.scaling.tmax / 3.0), 0.1 * r3.scaling.tmax / 3.0);
}

TEST(Lemma1Test, ConvergesExactlyAndStaysUnderConstantPerturbationBelowTheBand) {
  // |δ| = 1 < λ2 μ1²/2 = 2: the implicit scheme reaches (0, 0) exactly and stays there.
  SuperTwistingGains g{.lambda1 = 3.0, .lambda2 = 4.0, .mu1 = 1.0, .mu2 = 0.5};
  SigmaRunOptions o = lemma1_time_scales(g, SigmaRunOptions{.Delta = 1.0});
  for (Perturbation p : all_perturbations()) {
    const SigmaRun run = simulate_sigma_subsystem(g, {2.0, -3.0}, p, o);
    EXPECT_TRUE(run.converged) << to_string(p);
    EXPECT_LT(run.time, o.horizon);
  }
  // Above the band (|δ| = 3 > 2) the constant perturbation cannot be rejected.
  SigmaRunOptions strong = o;
  strong.Delta = 3.0;
  EXPECT_FALSE(simulate_sigma_subsystem(g, {2.0, -3.0}, Perturbation::plus, strong).converged);
}

TEST(Lemma1Test, MustFailWhenDeltaExceedsTheBand) {
  // Δ = 2.5 > λ2 μ1²/2 = 2: under δ = ±Δ the origin cannot hold the state (on it the implicit
  // step's w = ±h²Δ lies outside the discrete band h²λ2μ1²/2), so every run under a constant
  // perturbation fails to converge, whatever its initial state: the test must say violated, with
  // a witness that did not converge, at the horizon. The runs went through the lanes when this
  // CPU has them.
  SuperTwistingGains g{.lambda1 = 6.0, .lambda2 = 4.0, .mu1 = 1.0, .mu2 = 0.5};
  Lemma1Options o = quick(2.5);
  o.run.horizon = 5.0;
  const Lemma1Result r = test_lemma1(g, o);
  EXPECT_EQ(r.verdict, Lemma1Verdict::violated);
  EXPECT_FALSE(r.witness.converged);
  EXPECT_EQ(r.max_time, r.run.horizon);
  const int grid = static_cast<int>(o.radii.size()) * o.directions;
  EXPECT_GE(r.not_converged, 2 * grid);
  EXPECT_EQ(r.engine, testing::cpu_runs_simd() ? SigmaEngine::lanes : SigmaEngine::scalar);
  for (const std::array<double, 2> z0 : {std::array<double, 2>{1e-3, 0.0}, {0.0, -1e5}, {-3.0, 7.0}}) {
    EXPECT_FALSE(simulate_sigma_subsystem(g, z0, Perturbation::plus, r.run).converged);
    EXPECT_FALSE(simulate_sigma_subsystem(g, z0, Perturbation::minus, r.run).converged);
  }
}

TEST(Lemma1Test, TheResultDoesNotDependOnTheThreadCount) {
  SuperTwistingGains g{.lambda1 = 20.0, .lambda2 = 2.5, .mu1 = 1.0, .mu2 = 1.0};
  Lemma1Options o = quick(0.5);
  o.radii = {1e-2, 1e-1, 1.0};  // every grid run converges, so every perturbation searches
  o.directions = 4;
  o.search_evaluations = 24;
  o.threads = 1;
  const Lemma1Result one = test_lemma1(g, o);
  o.threads = 3;
  const Lemma1Result three = test_lemma1(g, o);
  EXPECT_GT(one.search_runs, 0);
  EXPECT_EQ(one.max_time, three.max_time);
  EXPECT_EQ(one.witness.z0, three.witness.z0);
  EXPECT_EQ(one.witness.perturbation, three.witness.perturbation);
  EXPECT_EQ(one.grid_runs, three.grid_runs);
  EXPECT_EQ(one.search_runs, three.search_runs);
  EXPECT_EQ(one.not_converged, three.not_converged);
}

TEST(Lemma1Test, TheBatchRunsAreTheLoneRuns) {
  // simulate_sigma_subsystem_batch on lanes (when the CPU has them) and on doubles, and each point
  // alone: the same runs to the bit (uchosma/sim/sigma_subsystem.hpp).
  SuperTwistingGains g{.lambda1 = 4.4, .lambda2 = 3.0, .mu1 = 2.0, .mu2 = 4.0};
  SigmaRunOptions o = lemma1_time_scales(g, SigmaRunOptions{.Delta = 1.0});
  o.horizon = 3.0;
  std::vector<std::array<double, 2>> z0;
  for (double R : {1e-3, 1.0, 1e4})
    for (int d = 0; d < 7; ++d) z0.push_back({R * std::cos(0.9 * d), R * std::sin(0.9 * d)});
  for (Perturbation p : all_perturbations()) {
    SigmaEngine lanes = SigmaEngine::scalar, doubles = SigmaEngine::lanes;
    const auto a = simulate_sigma_subsystem_batch(g, z0, p, o, true, &lanes);
    const auto b = simulate_sigma_subsystem_batch(g, z0, p, o, false, &doubles);
    EXPECT_EQ(lanes, testing::cpu_runs_simd() ? SigmaEngine::lanes : SigmaEngine::scalar);
    EXPECT_EQ(doubles, SigmaEngine::scalar);
    for (std::size_t i = 0; i < z0.size(); ++i) {
      const SigmaRun c = simulate_sigma_subsystem(g, z0[i], p, o);
      EXPECT_EQ(a[i].time, b[i].time) << i;
      EXPECT_EQ(a[i].steps, b[i].steps) << i;
      EXPECT_EQ(a[i].converged, b[i].converged) << i;
      EXPECT_EQ(c.time, a[i].time) << i;
      EXPECT_EQ(c.steps, a[i].steps) << i;
    }
  }
}

}  // namespace
}  // namespace uchosma::verifier
