// write_report: report.json (to_json of the result), and report.md / report.html made from one
// document model (report_document.hpp) with the plots of report_plots.hpp. Every plot is drawn
// before anything is written, so a gnuplot failure leaves the folder as it was.
#include "uchosma_verify/report_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "report_document.hpp"
#include "report_plots.hpp"
#include "uchosma/report/atomic_file.hpp"

namespace uchosma::verifier {
namespace {

using report::Cell;
using report::Document;
using report::Table;

std::string num(double v, int digits = 6) {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  return fmt::format("{:.{}g}", v, digits);
}

std::string vec(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i], 6);
  return s + "]";
}

std::string settling_text(const SimResult& r) {
  if (r.status == SimStatus::settled && r.settling_time) return num(*r.settling_time, 6) + " s";
  if (r.entered_at) return "not settled (" + entry_note(r) + ")";
  return "not settled (" + std::string(to_string(r.status)) + ")";
}

std::string perturbation_text(Perturbation p) {
  switch (p) {
    case Perturbation::zero: return "δ = 0";
    case Perturbation::plus: return "δ = +Δ";
    case Perturbation::minus: return "δ = −Δ";
    case Perturbation::sign_sigma_rate: return "δ = Δ·sign(σ')";
    case Perturbation::sign_xi: return "δ = Δ·sign(Ξ)";
    case Perturbation::sign_sigma: return "δ = Δ·sign(σ)";
    case Perturbation::minus_sign_sigma: return "δ = −Δ·sign(σ)";
  }
  return std::string(to_string(p));
}

Cell yes_no(bool holds) { return Cell{holds ? "yes" : "NO", false, holds ? "ok" : "bad"}; }

std::vector<Cell> kv(std::string key, std::string value, std::string cls = {}) {
  return {Cell{std::move(key)}, Cell{std::move(value), false, std::move(cls)}};
}

void verdict_section(Document& doc, const Problem& problem, const VerificationResult& r) {
  doc.heading(1, "Verification report: " + r.conditions.problem);
  const std::string verdict(to_string(r.verdict));
  doc.paragraph("Verdict: " + verdict, "verdict-" + verdict);
  doc.list(r.reasons);
  std::string about;
  if (!problem.file.empty()) about += "Problem file " + problem.file.string() + ". ";
  const ScenarioRate& ds = r.delta_scenario;
  about += fmt::format("{} Δ = {} (bound on the rate of the lumped disturbance), horizon {} s, "
                       "settling ball ε = {}.",
                       ds.estimated ? "Estimated" : "Declared", num(ds.estimated ? ds.declared : problem.disturbance.Delta),
                       num(problem.scenario.horizon), num(problem.scenario.eps));
  if (!problem.scenario.measured_loops.empty()) {
    std::string names;
    for (const auto& n : problem.scenario.measured_loops) names += (names.empty() ? "" : ", ") + n;
    about += " Settling times and peak |u| are of the measured loops only ([scenario] measured_loops: " + names +
             "); every loop is simulated and its conditions checked.";
  }
  doc.paragraph(about);
  if (r.interrupted)
    doc.paragraph("The run was interrupted: the report shows what was done before the stop.", "warn");
  doc.paragraph("The data behind every plot is in the .dat file of the same name beside this report; "
                "report.json holds every number.",
                "note");
}

void conditions_section(Document& doc, const ConditionsCheck& c) {
  doc.heading(2, "Theorem 1 and Lemma 1 conditions");
  for (const auto& l : c.loops) {
    doc.heading(3, fmt::format("Loop {} — controller {} (order {})", l.loop, l.kind, l.order));
    if (!l.report) {
      doc.paragraph(l.note, "warn");
      continue;
    }
    if (!l.report->result.empty()) doc.paragraph("Conditions of " + l.report->result + ".");
    if (!l.applies())
      doc.paragraph(fmt::format("Not covered: {}. The conditions below are shown for reference only: they "
                                "certify nothing for this law.",
                                l.not_covered()),
                    "warn");
    Table t;
    t.header = {"condition", "holds", "value", "bound", "margin", "explanation"};
    for (const auto& cond : l.report->conditions)
      t.rows.push_back({Cell{cond.id, true}, yes_no(cond.holds), Cell{num(cond.value)}, Cell{num(cond.bound)},
                        Cell{num(cond.margin), false, cond.holds ? "" : "bad"}, Cell{cond.text}});
    doc.table(std::move(t));
    const auto& h = l.report->hurwitz;
    if (!h.coefficients.empty())
      doc.paragraph(fmt::format("Hurwitz polynomial coefficients a_1 … a_n = {}: {}; stability margin "
                                "−max Re(root) = {}.",
                                vec(h.coefficients), h.holds ? "Hurwitz" : "NOT Hurwitz", num(h.margin)));
    doc.paragraph(fmt::format("Lemma 1's T_max (eq. 6, as printed in the paper; a claim tested below, "
                              "not a proven bound) = {} s.",
                              num(l.report->tmax_lemma1)));
    doc.list(l.report->notes, "note");
  }
  const auto& d = c.delta;
  doc.paragraph(fmt::format("Declared Δ = {}; lumped-disturbance rate observed on the reference trajectory "
                            "= {} ({} samples; a lower bound of the true supremum).",
                            num(d.declared), num(d.observed), d.samples),
                d.too_small() ? "warn" : "");
  doc.list(c.warnings, "warn");
}

void scenario_rate_section(Document& doc, const ScenarioRate& s) {
  doc.heading(2, "Lumped-disturbance rate over the scenario");
  if (!s.observed) {
    doc.paragraph(fmt::format("Declared Δ = {}; |dF/dt| over the scenario is not observed: {}.", num(s.declared),
                              s.unavailable),
                  "note");
    return;
  }
  const std::string declared = s.estimated ? fmt::format("Estimated Δ = {} (Delta = \"estimate\": the observed sup "
                                                          "× Delta_margin {})", num(s.declared), num(s.margin))
                                           : fmt::format("Declared Δ = {}", num(s.declared));
  doc.paragraph(fmt::format("{}; sup |dF/dt| = {} over every step of the {} runs of the worst-case "
                            "search (grid, explicit ics, adversarial), evaluated exactly from the plant's "
                            "symbolic gradient, at t = {} s, x = {} (the {} case {}). Values on the runs: a lower "
                            "bound of the supremum over every state.",
                            declared, num(*s.observed), s.runs, num(s.t), vec(s.x), s.source, vec(s.ic)),
                s.too_small() ? "warn" : "");
  for (const auto& [name, conds] : s.sta_gain_observed) {
    Table t;
    t.header = {"condition (observed Δ)", "holds", "value", "bound", "margin", "meaning"};
    for (const auto& cond : conds)
      t.rows.push_back({Cell{cond.id + " (" + name + ")", true}, yes_no(cond.holds), Cell{num(cond.value)},
                        Cell{num(cond.bound)}, Cell{num(cond.margin), false, cond.holds ? "" : "bad"},
                        Cell{cond.text}});
    doc.table(std::move(t));
  }
}

void internal_dynamics_section(Document& doc, const std::optional<InternalDynamics>& d) {
  if (!d) return;
  doc.heading(2, "Internal dynamics");
  doc.paragraph(fmt::format("The chain coordinates leave {} direction(s) of the physical state free; no loop "
                            "controls them. Every run of the worst-case search tracked sup |x_j| before and after "
                            "t = {} s (the last quarter of the horizon): a run is still growing when a state's late "
                            "sup exceeds 1.01 × its sup before. Bounded here means over the simulated horizon.",
                            d->dim, num(d->late_from)));
  Table t;
  t.header = {"state", "sup |x| over the scenario", "sup |x| in the last quarter"};
  for (std::size_t j = 0; j < d->states.size(); ++j)
    t.rows.push_back({Cell{d->states[j], true}, Cell{num(d->sup[j])}, Cell{num(d->sup_late[j])}});
  doc.table(std::move(t));
  doc.paragraph("Verdict: " + d->describe() + ".", d->verdict == InternalVerdict::bounded ? "" : "warn");
}

void lemma1_section(Document& doc, const VerificationResult& r) {
  doc.heading(2, "Lemma 1 test (σ-subsystem)");
  if (r.lemma1.empty()) {
    doc.paragraph("No loop has a super-twisting part, or the Lemma 1 test was not run.", "note");
    return;
  }
  doc.paragraph("The (σ, Ξ) subsystem σ' = −λ1 φ1(σ) + Ξ, Ξ' = −λ2 φ2(σ) + δ with |δ| ≤ Δ is simulated from "
                "initial states over many orders of magnitude under the worst-case perturbations, then "
                "the convergence time is maximised by a global search; the largest time found is "
                "compared with T_max.");
  for (std::size_t i = 0; i < r.lemma1.size(); ++i) {
    const Lemma1Result& l = r.lemma1[i];
    const std::string loop = i < r.lemma1_loops.size() ? r.lemma1_loops[i] : fmt::format("{}", i + 1);
    doc.heading(3, "Loop " + loop + ": " + std::string(to_string(l.verdict)));
    const std::string why = i < r.lemma1_not_covered.size() ? r.lemma1_not_covered[i] : "";
    if (!why.empty())
      doc.paragraph("Not covered: " + why + ". Lemma 1 does not speak about this law: the test below is for "
                    "reference and decides nothing.",
                    "warn");
    const bool violated = l.verdict == Lemma1Verdict::violated;
    Table t;
    t.header = {"quantity", "value"};
    t.rows.push_back(kv("verdict", std::string(to_string(l.verdict)), violated ? "bad" : "ok"));
    t.rows.push_back(kv("largest convergence time found", num(l.max_time) + " s", violated ? "bad" : ""));
    t.rows.push_back(kv("T_max (Lemma 1, eq. 6)", num(l.tmax) + " s"));
    if (l.tmax > 0) t.rows.push_back(kv("ratio max time / T_max", num(l.max_time / l.tmax, 4)));
    t.rows.push_back(kv("witness initial state (σ0, Ξ0)", vec({l.witness.z0[0], l.witness.z0[1]})));
    t.rows.push_back(kv("witness perturbation",
                        perturbation_text(l.witness.perturbation) + " (\"" +
                            std::string(to_string(l.witness.perturbation)) + "\" in report.json)"));
    t.rows.push_back(kv("witness converged",
                        l.witness.converged ? fmt::format("yes, at {} s ({} steps)", num(l.witness.time), l.witness.steps)
                                            : fmt::format("no: still moving at the horizon {} s (the time is a lower bound)",
                                                          num(l.witness.time)),
                        l.witness.converged ? "" : "warn"));
    t.rows.push_back(kv("runs", fmt::format("{} grid runs, {} search runs, {} did not converge", l.grid_runs,
                                            l.search_runs, l.not_converged)));
    t.rows.push_back(kv("simulation", fmt::format("implicit step h = {} s, horizon {} s, dwell {} s", num(l.run.step),
                                                  num(l.run.horizon), num(l.run.dwell))));
    if (!l.tried.empty()) t.rows.push_back(kv("what was tried", l.tried));
    doc.table(std::move(t));

    const ScalingCheck& s = l.scaling;
    Table st;
    st.header = {"time-scaling check", "value"};
    st.rows.push_back(kv("symmetry", fmt::format("(λ1, λ2, Δ) → ({0}λ1, {0}²λ2, {0}²Δ), (σ0, Ξ0) → (σ0, {0}Ξ0), "
                                                 "t → t/{0}",
                                                 num(s.c))));
    st.rows.push_back(kv("from (σ0, Ξ0)", vec({s.z0[0], s.z0[1]})));
    st.rows.push_back(kv("T at the problem's gains", num(s.time) + " s"));
    st.rows.push_back(kv("T at the scaled gains", fmt::format("{} s (T/c = {} s, relative error {})", num(s.time_scaled),
                                                              num(s.c > 0 ? s.time / s.c : 0.0), num(s.relative_error, 3))));
    const double expected = s.c > 0 ? s.tmax / s.c : 0.0;
    const bool tmax_scales =
        std::abs(s.tmax_scaled - expected) <= 1e-9 * std::max(std::abs(expected), 1e-300);
    st.rows.push_back(kv("T_max at both gain sets",
                         fmt::format("{} s and {} s; a time would scale to T_max/c = {} s{}", num(s.tmax),
                                     num(s.tmax_scaled), num(expected),
                                     tmax_scales ? "" : ": T_max does not scale like a time"),
                         tmax_scales ? "" : "warn"));
    doc.table(std::move(st));
  }
}

std::string source_of(const WorstCase& wc, const std::vector<double>& ic) {
  auto in = [&](const std::vector<CaseResult>& v) {
    return std::any_of(v.begin(), v.end(), [&](const CaseResult& c) { return c.ic == ic; });
  };
  if (in(wc.adversarial)) return "adversarial refinement";
  if (in(wc.grid)) return "grid";
  if (in(wc.explicit_ics)) return "explicit ics";
  return "";
}

std::vector<Cell> case_row(const std::string& source, const CaseResult& c) {
  const auto& r = c.result;
  const double rate = r.t_end > 0 ? r.total_variation / r.t_end : 0.0;
  return {Cell{source},
          Cell{vec(c.ic)},
          Cell{settling_text(r), false, r.status == SimStatus::settled ? "" : "bad"},
          Cell{num(r.peak_u)},
          Cell{num(rate)},
          Cell{num(r.integral_u2)}};
}

void worst_case_section(Document& doc, const WorstCase& wc) {
  doc.heading(2, "Closed-loop worst case");
  const auto& w = wc.worst.result;
  const bool settled = w.status == SimStatus::settled && w.settling_time.has_value();
  Table t;
  t.header = {"quantity", "value"};
  t.rows.push_back(kv("worst settling time", settling_text(w), settled ? "" : "bad"));
  const std::string src = source_of(wc, wc.worst.ic);
  t.rows.push_back(kv("its initial condition", vec(wc.worst.ic) + (src.empty() ? "" : " (" + src + ")")));
  t.rows.push_back({Cell{"disturbance"}, Cell{wc.disturbance.empty() ? "0" : wc.disturbance, true}});
  if (!w.message.empty()) t.rows.push_back(kv("why it stopped", w.message, "warn"));
  std::string statuses;
  for (const auto& [name, count] : wc.statuses) statuses += (statuses.empty() ? "" : ", ") + fmt::format("{} {}", name, count);
  t.rows.push_back(kv("statuses (grid + explicit ics)", statuses.empty() ? "none" : statuses));
  t.rows.push_back(kv("settled fraction", fmt::format("{:.1f} %", 100.0 * wc.settled_fraction),
                      wc.settled_fraction < 1.0 ? "bad" : "ok"));
  std::string grid = wc.grid_shape.empty() ? "no grid" : fmt::format("{} ({} cases)", fmt::join(wc.grid_shape, " × "), wc.grid.size());
  t.rows.push_back(kv("cases", fmt::format("grid {}, {} explicit ics, {} adversarial starts ({} simulations)", grid,
                                           wc.explicit_ics.size(), wc.adversarial.size(), wc.adversarial_evaluations)));
  t.rows.push_back(kv("peak |u|", num(wc.peak_u) + " at initial condition " + vec(wc.peak_u_ic)));
  t.rows.push_back(kv("chattering: max total variation of u per second", num(wc.max_total_variation_rate)));
  t.rows.push_back(kv("control effort: max ∫u² dt", num(wc.max_integral_u2)));
  doc.table(std::move(t));

  // The slowest cases: explicit ICs, adversarial results, and the five slowest grid cells.
  Table c;
  c.header = {"source", "initial condition", "settling time", "peak |u|", "total variation / T", "∫u² dt"};
  for (const auto& x : wc.explicit_ics) c.rows.push_back(case_row("explicit ics", x));
  for (const auto& x : wc.adversarial) c.rows.push_back(case_row("adversarial", x));
  std::vector<const CaseResult*> grid_sorted;
  for (const auto& x : wc.grid) grid_sorted.push_back(&x);
  std::stable_sort(grid_sorted.begin(), grid_sorted.end(), [](const CaseResult* a, const CaseResult* b) {
    return worse_outcome(a->result, b->result);
  });
  for (std::size_t i = 0; i < std::min<std::size_t>(5, grid_sorted.size()); ++i)
    c.rows.push_back(case_row(fmt::format("grid (#{} slowest)", i + 1), *grid_sorted[i]));
  if (!c.rows.empty()) {
    doc.paragraph("The explicit initial conditions, the adversarial refinements and the slowest grid cells:");
    doc.table(std::move(c));
  }
}

// The gap to any controller (docs/theory.md §12): what no controller within the same input bound
// can beat, beside the worst case above.
void minimum_time_section(Document& doc, const VerificationResult& r) {
  if (!r.minimum_time) return;
  const MinimumTimeGap& g = *r.minimum_time;
  doc.heading(2, "The gap to any controller");
  const bool stated = g.u_max_source == "tuning.u_max";
  doc.paragraph(fmt::format("A lower bound on the settling time of every controller whose inputs obey |u| ≤ u_max, "
                            "u_max {} (README.md, \"The gap to any controller\").",
                            stated ? "the problem's tuning.u_max"
                                   : "the peak |u| these gains used over the scenario (the problem has no tuning.u_max): "
                                     "no controller whose input stays within what these gains used settles faster"));
  if (!g.computed) {
    doc.paragraph("Not computed: " + g.why + ".", "note");
    return;
  }
  const auto& w = r.worst_case.worst.result;
  Table t;
  t.header = {"quantity", "value"};
  t.rows.push_back(kv("u_max (" + g.u_max_source + ")", num(g.u_max)));
  t.rows.push_back(kv("from the worst case's start " + vec(g.worst_ic),
                      std::string("≥ ") + num(g.at_worst_ic, 4) + " s (these gains: " + settling_text(w) + ")"));
  t.rows.push_back(kv("from the scenario's hardest start " + vec(g.hardest_ic), std::string("≥ ") + num(g.over_scenario, 4) + " s"));
  std::string rates;
  for (std::size_t m = 0; m < g.rate_bounds.size(); ++m)
    rates += fmt::format("{}{} ({}; {})", m ? ", " : "", num(g.rate_bounds[m]),
                         m >= g.rate_sources.size()            ? std::string()
                         : g.rate_sources[m] == "reachable box" ? "the reachable box of the hardest start"
                                                                : g.rate_sources[m],
                         m < g.methods.size() ? g.methods[m] : "");
  t.rows.push_back(kv("rate bound per measured loop (source; method)", rates));
  if (g.fallbacks > 0)
    t.rows.push_back(kv("starts that fell back to the order-2 bound", std::to_string(g.fallbacks), "warn"));
  if (r.worst_case.peak_u > g.u_max)
    t.rows.push_back(kv("these gains' peak |u|", num(r.worst_case.peak_u) + " exceeds u_max: the bound is not one on them",
                        "warn"));
  doc.table(std::move(t));
}

void uniformity_section(Document& doc, const VerificationResult& r, report::Plot* plot) {
  doc.heading(2, "Uniformity study: T(R)");
  if (!r.uniformity) {
    doc.paragraph("The uniformity study was not run.", "note");
    return;
  }
  const UniformityStudy& u = *r.uniformity;
  doc.paragraph("Verdict: " + std::string(to_string(u.verdict)) + (u.law.empty() ? "" : " — " + u.law),
                u.verdict == UniformityVerdict::uniform ? "" : "warn");
  Table t;
  t.header = {"R", "worst"};
  for (const auto& d : u.directions) t.header.push_back(d);
  for (std::size_t i = 0; i < u.radii.size(); ++i) {
    std::vector<Cell> row{Cell{num(u.radii[i], 4)}};
    // The last radius of a range-limited study: a run left the divergence limit or the plant's
    // domain there, which is the end of what the study measures, not a settling time.
    const bool range_end = u.range_limited && i + 1 == u.radii.size();
    auto cell = [range_end](double v) {
      if (std::isfinite(v)) return Cell{num(v, 5) + " s"};
      return range_end ? Cell{"beyond the range", false, "warn"} : Cell{"not settled", false, "bad"};
    };
    row.push_back(cell(i < u.worst.size() ? u.worst[i] : std::numeric_limits<double>::quiet_NaN()));
    for (std::size_t k = 0; k < u.directions.size(); ++k)
      row.push_back(cell(k < u.times.size() && i < u.times[k].size() ? u.times[k][i]
                                                                   : std::numeric_limits<double>::quiet_NaN()));
    t.rows.push_back(std::move(row));
  }
  doc.table(std::move(t));
  std::vector<std::string> fits;
  fits.push_back(fmt::format("T ≈ {} + {}·log10 R (rms residual {} s)", num(u.log_a, 4), num(u.log_b, 4), num(u.log_rms, 3)));
  fits.push_back(fmt::format("T ≈ {} + {}·R^{} (rms residual {} s)", num(u.pow_a, 4), num(u.pow_c, 4), num(u.pow_p, 4),
                             num(u.pow_rms, 3)));
  if (u.lambda_min > 0)
    fits.push_back(fmt::format("docs/theory.md §8 prediction: slowest rate λ_min = {}, growth ln(10)/λ_min = {} s per "
                               "decade of R (fitted: {} s per decade)",
                               num(u.lambda_min, 4), num(u.predicted_slope, 4), num(u.log_b, 4)));
  if (!u.stopped.empty()) fits.push_back("radii stop at " + num(u.radii.empty() ? 0.0 : u.radii.back(), 3) + ": " + u.stopped);
  doc.list(std::move(fits));
  if (plot != nullptr && !plot->name.empty())
    doc.figure({plot->name + ".svg", plot->svg, plot->caption});
}

/// A study in one table cell: its verdict and what supports it.
Cell uniformity_cell(const UniformityStudy& u) {
  std::string text(to_string(u.verdict));
  if (u.verdict == UniformityVerdict::uniform) {
    text += fmt::format(": T(R) ≤ {} s for R ≤ {}", num(u.bound, 4), num(u.settled_radius_max, 3));
  } else if (u.verdict == UniformityVerdict::grows) {
    const bool beyond = !u.range_limited && !u.worst.empty() && !std::isfinite(u.worst.back());
    double least = std::numeric_limits<double>::quiet_NaN();
    for (double t : u.worst)
      if (std::isfinite(t)) least = std::isnan(least) ? t : std::min(least, t);
    text += beyond ? fmt::format(": not settled within the horizon from R = {}", num(u.radii.back(), 3))
                   : fmt::format(": T(R) from {} s to {} s for R ≤ {} (fit {} s per decade)", num(least, 4),
                                 num(u.bound, 4), num(u.settled_radius_max, 3), num(u.log_b, 3));
  } else if (!u.stopped.empty()) {
    text += ": " + u.stopped;
  }
  return Cell{text, false, u.verdict == UniformityVerdict::uniform ? "ok" : "warn"};
}

void comparison_section(Document& doc, const VerificationResult& r, const report::Plot& plot) {
  if (!r.comparison) return;
  const Comparison& c = *r.comparison;
  doc.heading(2, "Comparison");
  doc.paragraph("Every controller runs the same plant, the same initial conditions (the scenario's grid and explicit "
                "ics) and the same disturbance; the figures are maxima over those cases (no adversarial search). "
                "Chattering is the total variation of u per second of simulated time; the disturbance-estimate "
                "error is sup |(−v) − F| after settling, for laws that estimate the disturbance.");
  const bool studies = std::any_of(c.rows.begin(), c.rows.end(), [](const ComparisonRow& row) {
    return row.uniformity.has_value();
  });
  if (studies)
    doc.paragraph("T(R) is each row's uniformity study (the same radii and directions as the section "
                  "\"Uniformity study: T(R)\", whose figure shows every row's worst T(R)).");
  Table t;
  t.header = {"controller", "gains", "worst settling time", "its initial condition", "settled", "peak |u|",
              "total variation / s", "max ∫u² dt", "estimate error", "continuous"};
  if (studies) t.header.push_back("T(R)");
  std::vector<std::string> notes;
  for (const ComparisonRow& row : c.rows) {
    std::string gains = row.source == "registry example" ? "registry example" : row.source == "table" ? "[compare." + row.label + "]" : row.source == "problem" ? "[controller]" : "gains file";
    if (!row.error.empty()) {
      t.rows.push_back({Cell{row.label}, Cell{gains}, Cell{"could not run: " + row.error, false, "bad"}, Cell{}, Cell{},
                        Cell{}, Cell{}, Cell{}, Cell{}, Cell{row.continuous ? "yes" : "no"}});
      if (studies) t.rows.back().push_back(Cell{});
      continue;
    }
    const bool settled = row.worst.status == SimStatus::settled;
    t.rows.push_back({Cell{row.label}, Cell{gains}, Cell{settling_text(row.worst), false, settled ? "" : "bad"},
                      Cell{vec(row.worst_ic)},
                      Cell{fmt::format("{:.1f} % of {}", 100.0 * row.settled_fraction, row.cases), false,
                           row.settled_fraction < 1.0 ? "bad" : ""},
                      Cell{num(row.peak_u)}, Cell{num(row.max_total_variation_rate)}, Cell{num(row.max_integral_u2)},
                      Cell{row.disturbance_error ? num(*row.disturbance_error) : (row.has_estimate ? "not settled" : "no estimate")},
                      Cell{row.continuous ? "yes" : "no"}});
    if (studies) t.rows.back().push_back(row.uniformity ? uniformity_cell(*row.uniformity) : Cell{"not run"});
    if (row.source == "registry example")
      notes.push_back(row.label + ": no [compare." + row.label + "] table, so it runs with the registry's example gains for "
                      "this order — " + fmt::format("{}", fmt::join(row.laws, "; ")));
    else
      notes.push_back(row.label + ": " + fmt::format("{}", fmt::join(row.laws, "; ")));
  }
  doc.table(std::move(t));
  doc.list(std::move(notes), "note");
  if (!plot.name.empty()) doc.figure({plot.name + ".svg", plot.svg, plot.caption});
}

}  // namespace

ReportFiles write_report(const Problem& problem, const VerificationResult& result,
                         const std::filesystem::path& dir, const std::vector<ReportSection>& extra) {
  const WorstCase& wc = result.worst_case;
  std::size_t n = wc.grid_shape.size();
  if (n == 0) n = !wc.worst.ic.empty() ? wc.worst.ic.size() : problem.plant ? static_cast<std::size_t>(problem.plant->ic_dim()) : 0;
  const std::vector<std::string> names = report::coordinate_names(problem, n);

  // Every plot first: gnuplot is what can fail for reasons outside our control.
  std::string no_map;
  std::vector<report::Plot> maps = report::heatmap_plots(wc, names, &no_map);
  report::Plot traj = report::trajectory_plot(wc, names, problem.scenario.eps);
  report::Plot unif;
  if (result.uniformity) {
    std::vector<std::pair<std::string, double>> tmax;
    for (std::size_t i = 0; i < result.lemma1.size(); ++i)
      tmax.emplace_back(i < result.lemma1_loops.size() ? result.lemma1_loops[i] : fmt::format("loop {}", i + 1),
                        result.lemma1[i].tmax);
    unif = report::uniformity_plot(*result.uniformity, tmax, problem.scenario.horizon,
                                   result.comparison ? &*result.comparison : nullptr);
  }
  report::Plot comp;
  if (result.comparison) comp = report::comparison_plot(*result.comparison, names);
  std::vector<report::Plot*> all;
  for (auto& m : maps) all.push_back(&m);
  if (!comp.name.empty()) all.push_back(&comp);
  if (!unif.name.empty()) all.push_back(&unif);
  if (!traj.name.empty()) all.push_back(&traj);
  for (report::Plot* p : all) report::render(*p);

  Document doc;
  verdict_section(doc, problem, result);
  conditions_section(doc, result.conditions);
  lemma1_section(doc, result);
  worst_case_section(doc, wc);
  minimum_time_section(doc, result);
  scenario_rate_section(doc, result.delta_scenario);
  if (result.conditions.delta_box)
    doc.paragraph("Interval bound over Delta_box: " + describe(*result.conditions.delta_box) +
                      ". A bound over that box only: it covers the runs where they stayed inside it.",
                  result.conditions.delta_box->runs_inside == "no" ? "warn" : "");
  internal_dynamics_section(doc, result.internal_dynamics);
  doc.heading(2, "Settling-time map");
  if (maps.empty()) {
    doc.paragraph(no_map, "note");
  } else {
    doc.paragraph("Each cell is one initial condition of the grid, coloured by its settling time; hatched red cells "
                  "did not settle (not settled within the horizon, diverged or out of work)." +
                  std::string(n > 2 ? " For n > 2 the maps are 2-D slices through the grid cell nearest to the worst "
                                      "case, one per pair of coordinates."
                                    : ""));
    for (const auto& m : maps) doc.figure({m.name + ".svg", m.svg, m.caption});
  }
  uniformity_section(doc, result, &unif);
  doc.heading(2, "Worst trajectory");
  if (traj.name.empty()) doc.paragraph("No trajectory of the worst case was recorded.", "note");
  else doc.figure({traj.name + ".svg", traj.svg, traj.caption});
  comparison_section(doc, result, comp);
  for (const ReportSection& s : extra) {
    doc.heading(2, s.heading);
    if (!s.intro.empty()) doc.paragraph(s.intro);
    doc.list(s.items);
  }

  ReportFiles files{dir / "report.json", dir / "report.md", dir / "report.html"};
  for (const report::Plot* p : all) {
    write_file_atomically(dir / (p->name + ".svg"), p->svg);
    write_file_atomically(dir / (p->name + ".dat"), p->data);
  }
  write_file_atomically(files.json, to_json(result).dump(2) + "\n");
  write_file_atomically(files.markdown, doc.markdown());
  write_file_atomically(files.html, doc.html("uchosma verification report: " + result.conditions.problem));
  return files;
}

}  // namespace uchosma::verifier
