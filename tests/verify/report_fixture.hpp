#pragma once
// A VerificationResult built by hand for the report tests (test_report*.cpp and the headless
// Chromium check of html_check.cmake): two loops, a 3 × 4 IC grid with two unsettled cells, a
// Lemma 1 counterexample on the first loop, a uniformity study whose largest radius does not
// settle. The numbers are made up; only their shape matters.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "uchosma/problem/problem.hpp"
#include "uchosma/theory/conditions.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verifier::fixture {

inline Problem problem() {
  Problem p;
  p.name = "fixture";
  p.disturbance.Delta = 8.0;
  p.scenario.ic_box = {{-2.0, 2.0}, {-3.0, 3.0}};
  p.scenario.grid = {3, 4};
  p.scenario.horizon = 10.0;
  p.scenario.eps = 1e-3;
  return p;
}

inline Condition condition(std::string id, bool holds, double value, double bound, std::string text) {
  Condition c;
  c.id = std::move(id);
  c.holds = holds;
  c.value = value;
  c.bound = bound;
  c.margin = value - bound;
  c.text = std::move(text);
  return c;
}

inline SimResult settled(double t) {
  SimResult r;
  r.status = SimStatus::settled;
  r.settling_time = t;
  r.t_end = 10.0;
  r.peak_u = 10.0 * t;
  r.total_variation = 50.0 * t;
  r.integral_u2 = 3.0 * t;
  return r;
}

inline SimResult unsettled(SimStatus s) {
  SimResult r;
  r.status = s;
  r.t_end = s == SimStatus::diverged ? 4.0 : 10.0;
  r.peak_u = 400.0;
  r.total_variation = 900.0;
  r.integral_u2 = 77.0;
  if (s == SimStatus::diverged) r.message = "|x| above the divergence limit 1e12";
  return r;
}

/// Two loops, grid `shape` over [-2, 2] × [-3, 3] × [-1, 1]… (any rank), row-major. The cell at the
/// largest corner does not settle (the worst case) and the smallest corner diverges.
inline VerificationResult result(std::vector<int> shape = {3, 4}) {
  VerificationResult r;
  r.conditions.problem = "fixture";
  {
    LoopConditions l;
    l.loop = "pitch";
    l.order = 2;
    l.kind = "uchosma";
    l.controller = {{"kind", "uchosma"}};
    TheoremReport t;
    t.conditions = {
        condition("sta_gain_1", false, 4.4, 5.657, "λ1 = 4.4 must exceed 2√Δ = 5.657 <script>alert(1)</script> & co"),
        condition("sta_gain_2", false, 3.0, 16.0, "λ2 = 3 must exceed 2Δ = 16"),
        condition("alpha_range", true, 0.5, 1.0, "0 < α = 0.5 < 1"),
        condition("alpha_recursion", true, 0.0, 1e-12, "the α_i obey eq. (13)"),
        condition("chi_positive", true, 5.0, 0.0, "χ_i > 0"),
        condition("gain_dominance", true, 5.0, 5.0 * 0.5, "k_i > χ_i Δ0^{1−α_i}"),
        condition("hurwitz", true, 0.9, 0.0, "s^2 + 12 s + 10 is Hurwitz | margin 0.9"),
    };
    t.hurwitz.coefficients = {10.0, 12.0};
    t.hurwitz.holds = true;
    t.hurwitz.margin = 0.901;
    t.tmax_lemma1 = 1.038;
    t.notes = {"α close enough to 1 cannot be checked analytically"};
    l.report = t;
    r.conditions.loops.push_back(l);
  }
  {
    LoopConditions l;
    l.loop = "yaw";
    l.order = 2;
    l.kind = "uniform_sta";
    l.controller = {{"kind", "uniform_sta"}};
    l.report = check_lemma1(SuperTwistingGains{.lambda1 = 20.0, .lambda2 = 2.5, .mu1 = 1.0, .mu2 = 1.0}, 1.0);
    r.conditions.loops.push_back(l);
  }
  r.conditions.delta.declared = 8.0;
  r.conditions.delta.observed = 7.99;
  r.conditions.delta.samples = 20001;

  Lemma1Result bad;
  bad.verdict = Lemma1Verdict::violated;
  bad.tmax = 0.476;
  bad.max_time = 4.1;
  bad.witness.z0 = {1e6, -1e6};
  bad.witness.perturbation = Perturbation::sign_xi;
  bad.witness.converged = true;
  bad.witness.time = 4.1;
  bad.witness.steps = 41000;
  bad.grid_runs = 12 * 8 * 7;
  bad.search_runs = 2800;
  bad.run = {.Delta = 1.0, .step = 1e-4, .horizon = 20.0, .dwell = 0.4};
  bad.scaling = {.c = 2.0, .z0 = {1.0, 1.0}, .time = 3.0, .time_scaled = 1.5, .relative_error = 0.0,
                 .tmax = 0.476, .tmax_scaled = 0.3};
  bad.tried = "radii 1e-3 … 1e8 × 8 directions × 7 perturbations, then DIRECT-L over direction and log-radius";
  Lemma1Result good = bad;
  good.verdict = Lemma1Verdict::holds_in_tests;
  good.tmax = 192.0;
  good.max_time = 2.0;
  good.witness.perturbation = Perturbation::sign_sigma_rate;
  r.lemma1 = {bad, good};
  r.lemma1_loops = {"pitch", "yaw"};

  WorstCase& wc = r.worst_case;
  wc.grid_shape = shape;
  const std::size_t n = shape.size();
  std::size_t cells = 1;
  for (int s : shape) cells *= static_cast<std::size_t>(s);
  const double half[] = {2.0, 3.0, 1.0, 1.0, 1.0, 1.0};
  for (std::size_t k = 0; k < cells; ++k) {
    CaseResult c;
    std::size_t rest = k;
    std::vector<std::size_t> idx(n);
    for (std::size_t i = n; i-- > 0;) {
      idx[i] = rest % static_cast<std::size_t>(shape[i]);
      rest /= static_cast<std::size_t>(shape[i]);
    }
    double t = 1.0;
    bool top = true, bottom = true;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = -half[i] + 2.0 * half[i] * static_cast<double>(idx[i]) / (shape[i] - 1);
      c.ic.push_back(x);
      t += 0.5 * std::abs(x);
      top = top && idx[i] + 1 == static_cast<std::size_t>(shape[i]);
      bottom = bottom && idx[i] == 0;
    }
    c.result = top ? unsettled(SimStatus::not_settled) : bottom ? unsettled(SimStatus::diverged) : settled(t);
    wc.grid.push_back(c);
  }
  wc.explicit_ics = {CaseResult{{1.0, 1.0}, settled(2.0)}};
  wc.explicit_ics[0].ic.resize(n, 1.0);
  wc.adversarial = {CaseResult{wc.grid.back().ic, unsettled(SimStatus::not_settled)}};
  for (double& x : wc.adversarial[0].ic) x *= 0.95;
  wc.adversarial_evaluations = 60;
  wc.disturbance = "0.5*sin(2*t) + 0.1*x1";
  wc.worst = wc.grid.back();
  wc.settled_fraction = static_cast<double>(cells - 2 + 1) / static_cast<double>(cells + 1);
  wc.statuses = {{"settled", static_cast<int>(cells - 2 + 1)}, {"not_settled", 1}, {"diverged", 1}};
  wc.peak_u = 400.0;
  wc.peak_u_ic = wc.grid.front().ic;
  wc.max_total_variation_rate = 225.0;
  wc.max_integral_u2 = 77.0;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    wc.worst_trajectory.t.push_back(t);
    std::vector<double> e;
    for (std::size_t i = 0; i < n; ++i) e.push_back(wc.worst.ic[i] * std::exp(-t) * std::cos(t * (1.0 + i)) + 0.01);
    wc.worst_trajectory.e.push_back(e);
    wc.worst_trajectory.x.push_back(e);
    wc.worst_trajectory.u.push_back({-5.0 * e[0], std::sin(40.0 * t)});
  }

  UniformityStudy u;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  u.radii = {1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e4};
  u.directions = {"axis 1", "axis 2", "diagonal +"};
  u.times = {{1.0, 1.5, 2.0, 2.6, 3.1, 3.7, nan},
             {1.1, 1.6, 2.2, 2.7, 3.3, 3.9, 4.4},
             {1.0, 1.4, 2.1, 2.5, 3.2, 3.8, 4.5}};
  u.worst = {1.1, 1.6, 2.2, 2.7, 3.3, 3.9, nan};
  u.stopped = "R = 1e4 does not settle within the horizon along axis 1";
  u.log_a = 2.15;
  u.log_b = 0.56;
  u.log_rms = 0.03;
  u.pow_a = 0.5;
  u.pow_c = 1.7;
  u.pow_p = 0.1;
  u.pow_rms = 0.05;
  u.lambda_min = 4.1;
  u.predicted_slope = std::log(10.0) / 4.1;
  u.verdict = UniformityVerdict::grows;
  u.law = "T ≈ 2.15 + 0.56 log10 R";
  r.uniformity = u;

  r.verdict = Verdict::violated;
  r.reasons = {"sta_gain_1 fails on loop pitch", "Lemma 1: T = 4.1 s > T_max = 0.476 s from (1e6, -1e6)"};
  r.elapsed_seconds = 1.5;
  return r;
}

/// A fresh folder for one test's report: $UCHOSMA_REPORT_OUT when set (the Chromium check reads
/// the report from there), else a new folder under the system temporary directory.
inline std::filesystem::path report_dir(const std::string& test) {
  if (const char* out = std::getenv("UCHOSMA_REPORT_OUT"); out != nullptr && *out != '\0') return out;
  auto dir = std::filesystem::temp_directory_path() /
             ("uchosma-report-" + test + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace uchosma::verifier::fixture
