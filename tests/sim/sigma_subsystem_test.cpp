// Lemma 1's σ-subsystem model (uchosma/sim/sigma_subsystem.hpp) on its two paths. The lanes and
// the doubles run one template with +, −, ×, ÷ and √ only (IEEE-exact, no contraction), so the
// stated tolerance between them is zero: every run's step count and convergence step agree to
// the bit. The tests fail, rather than compare doubles with doubles, when this CPU runs the vector
// kernels and the lane path was not used. The closed-form cases follow from the implicit step
// (docs/theory.md §11): inside the discrete band |w| ≤ h²λ2μ1²/2 the step lands on σ = 0 exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sanitized_build.hpp"
#include "sim/simd_cpu.hpp"
#include "uchosma/sim/sigma_subsystem.hpp"

namespace uchosma {
namespace {

const SigmaPerturbation kAll[] = {
    SigmaPerturbation::zero,     SigmaPerturbation::plus,       SigmaPerturbation::minus,
    SigmaPerturbation::sign_sigma_rate, SigmaPerturbation::sign_xi, SigmaPerturbation::sign_sigma,
    SigmaPerturbation::minus_sign_sigma};

SigmaSubsystem model(StaLaw law, SigmaPerturbation p, double Delta, double h, double horizon) {
  SigmaSubsystem s;
  s.law = law;
  s.perturbation = p;
  s.Delta = Delta;
  s.h = h;
  s.n_steps = std::ceil(horizon / h);
  s.dwell_steps = 50;
  return s;
}

// Initial states over many orders of magnitude in every direction, seeded, plus the origin and
// points on the axes.
void initial_states(int n, std::vector<double>* s0, std::vector<double>* x0) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lr(-4.0, 6.0), th(0.0, 2.0 * std::numbers::pi);
  s0->assign({0.0, 1.0, -1.0, 0.0, 0.0});
  x0->assign({0.0, 0.0, 0.0, 1.0, -1e3});
  while (static_cast<int>(s0->size()) < n) {
    const double R = std::pow(10.0, lr(rng)), a = th(rng);
    s0->push_back(R * std::cos(a));
    x0->push_back(R * std::sin(a));
  }
}

SigmaEngine expected_engine() {
  return testing::cpu_runs_simd() ? SigmaEngine::lanes : SigmaEngine::scalar;
}

TEST(SigmaSubsystem, LanesAgreeWithDoublesToTheBit) {
  const int n = testing::full_or_light(203, 37);  // not a multiple of the lane width
  std::vector<double> s0, x0;
  initial_states(n, &s0, &x0);
  // robot_arm's gains (corrected φ2), the standard super-twisting algorithm, the as-printed φ2
  const StaLaw laws[] = {{4.4, 3.0, 2.0, 4.0, true}, {3.0, 4.0, 1.0, 0.0, true}, {4.4, 3.0, 2.0, 4.0, false}};
  int converged = 0, not_converged = 0;
  for (const StaLaw& law : laws) {
    for (SigmaPerturbation p : kAll) {
      const SigmaSubsystem s = model(law, p, 1.0, 1e-3, testing::full_or_light(3.0, 0.5));
      std::vector<SigmaOutcome> lanes(s0.size()), doubles(s0.size());
      EXPECT_EQ(run_sigma_subsystem(s, s0.data(), x0.data(), s0.size(), lanes.data(), true), expected_engine());
      EXPECT_EQ(run_sigma_subsystem(s, s0.data(), x0.data(), s0.size(), doubles.data(), false),
                SigmaEngine::scalar);
      for (std::size_t i = 0; i < s0.size(); ++i) {
        EXPECT_EQ(lanes[i].steps, doubles[i].steps) << i;
        EXPECT_EQ(lanes[i].since, doubles[i].since) << i;
        EXPECT_EQ(lanes[i].converged, doubles[i].converged) << i;
        (doubles[i].converged ? converged : not_converged) += 1;
      }
    }
  }
  // both kinds of run were compared
  EXPECT_GT(converged, 100);
  EXPECT_GT(not_converged, 100);
}

TEST(SigmaSubsystem, ARunDoesNotDependOnItsBatch) {
  std::vector<double> s0, x0;
  initial_states(testing::full_or_light(40, 12), &s0, &x0);
  const SigmaSubsystem s = model({4.4, 3.0, 2.0, 4.0, true}, SigmaPerturbation::sign_sigma_rate, 1.0, 1e-3, 2.0);
  std::vector<SigmaOutcome> all(s0.size());
  EXPECT_EQ(run_sigma_subsystem(s, s0.data(), x0.data(), s0.size(), all.data()), expected_engine());
  // reversed order, and each point alone
  std::vector<double> rs(s0.rbegin(), s0.rend()), rx(x0.rbegin(), x0.rend());
  std::vector<SigmaOutcome> reversed(s0.size());
  run_sigma_subsystem(s, rs.data(), rx.data(), rs.size(), reversed.data());
  for (std::size_t i = 0; i < s0.size(); ++i) {
    SigmaOutcome alone;
    run_sigma_subsystem(s, &s0[i], &x0[i], 1, &alone);
    const SigmaOutcome& r = reversed[s0.size() - 1 - i];
    EXPECT_EQ(alone.steps, all[i].steps) << i;
    EXPECT_EQ(alone.since, all[i].since) << i;
    EXPECT_EQ(r.steps, all[i].steps) << i;
    EXPECT_EQ(r.since, all[i].since) << i;
  }
}

TEST(SigmaSubsystem, MirrorSymmetryIsExact) {
  // The system is odd: (σ, Ξ, δ) → (−σ, −Ξ, −δ) maps runs to runs, and every operation of the
  // scheme commutes with negation exactly, so −z0 under −Δ is z0 under +Δ, and the state-feedback
  // perturbations map to themselves.
  std::vector<double> s0, x0;
  initial_states(testing::full_or_light(60, 16), &s0, &x0);
  std::vector<double> ms0, mx0;
  for (std::size_t i = 0; i < s0.size(); ++i) {
    ms0.push_back(-s0[i]);
    mx0.push_back(-x0[i]);
  }
  const StaLaw law{4.4, 3.0, 2.0, 4.0, true};
  const std::pair<SigmaPerturbation, SigmaPerturbation> pairs[] = {
      {SigmaPerturbation::plus, SigmaPerturbation::minus},
      {SigmaPerturbation::sign_xi, SigmaPerturbation::sign_xi},
      {SigmaPerturbation::sign_sigma_rate, SigmaPerturbation::sign_sigma_rate},
      {SigmaPerturbation::minus_sign_sigma, SigmaPerturbation::minus_sign_sigma}};
  for (const auto& [p, q] : pairs) {
    std::vector<SigmaOutcome> a(s0.size()), b(s0.size());
    run_sigma_subsystem(model(law, p, 1.0, 1e-3, 2.0), s0.data(), x0.data(), s0.size(), a.data());
    run_sigma_subsystem(model(law, q, 1.0, 1e-3, 2.0), ms0.data(), mx0.data(), ms0.size(), b.data());
    for (std::size_t i = 0; i < s0.size(); ++i) {
      EXPECT_EQ(a[i].steps, b[i].steps) << i;
      EXPECT_EQ(a[i].since, b[i].since) << i;
    }
  }
}

TEST(SigmaSubsystem, ClosedFormInsideTheDiscreteBand) {
  // δ = 0, h = 1/64, λ2 = 4, μ1 = 1: jump = h²λ2μ1²/2 = 2h². From (0, X) with h|X| ≤ jump the first
  // step has w = hX, so σ1 = 0 and Ξ1 = −σ0/h = 0: at the origin after 1 step. From (σ0, 0) with
  // |σ0| ≤ jump: σ1 = 0, Ξ1 = −σ0/h; then w = h Ξ1 = −σ0 (exact: h is a power of two), σ2 = 0 and
  // Ξ2 = 0: after 2 steps. Converged runs stop after dwell_steps more steps.
  const double h = 1.0 / 64.0, jump = 2.0 * h * h;
  const StaLaw law{3.0, 4.0, 1.0, 0.5, true};
  const SigmaSubsystem s = model(law, SigmaPerturbation::zero, 0.0, h, 10.0);
  const std::vector<double> s0 = {0.0, 0.0, 0.0, jump / 2, -jump, 0.0};
  const std::vector<double> x0 = {jump / h, -jump / (2 * h), 0.0, 0.0, 0.0, 0.0};
  const double since[] = {1, 1, 0, 2, 2, 0};
  std::vector<SigmaOutcome> out(s0.size());
  EXPECT_EQ(run_sigma_subsystem(s, s0.data(), x0.data(), s0.size(), out.data()), expected_engine());
  for (std::size_t i = 0; i < s0.size(); ++i) {
    EXPECT_TRUE(out[i].converged) << i;
    EXPECT_EQ(out[i].since, since[i]) << i;
    EXPECT_EQ(out[i].steps, since[i] + s.dwell_steps) << i;
  }
}

TEST(SigmaSubsystem, AConstantPerturbationAboveTheBandIsNeverRejected) {
  // δ = +Δ with Δ > λ2μ1²/2 (= 2 here): at σ = 0 the step has w = σ + hΞ + h²Δ, and on the origin
  // w = h²Δ > h²λ2μ1²/2, so the state cannot stay there: no run converges, every run takes all
  // n_steps steps (the scheme stays bounded). Just below the band every run converges.
  std::vector<double> s0, x0;
  initial_states(testing::full_or_light(50, 16), &s0, &x0);
  const StaLaw law{3.0, 4.0, 1.0, 0.5, true};
  std::vector<SigmaOutcome> out(s0.size());
  const SigmaSubsystem above = model(law, SigmaPerturbation::plus, 2.05, 1e-3, 3.0);
  EXPECT_EQ(run_sigma_subsystem(above, s0.data(), x0.data(), s0.size(), out.data()), expected_engine());
  for (std::size_t i = 0; i < s0.size(); ++i) {
    EXPECT_FALSE(out[i].converged) << i;
    EXPECT_EQ(out[i].steps, above.n_steps) << i;
  }
  const SigmaSubsystem below = model(law, SigmaPerturbation::plus, 1.5, 1e-3, 100.0);
  run_sigma_subsystem(below, s0.data(), x0.data(), s0.size(), out.data());
  for (std::size_t i = 0; i < s0.size(); ++i) EXPECT_TRUE(out[i].converged) << i;
}

}  // namespace
}  // namespace uchosma
