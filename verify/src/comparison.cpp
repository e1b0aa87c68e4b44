// Comparison runs: every row simulates the same initial conditions with simulate_batch.
#include "uchosma_verify/comparison.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "uchosma/problem/comparison.hpp"
#include "uchosma/sim/summary.hpp"
#include "uchosma_verify/verifier.hpp"
#include "sim_json.hpp"

namespace uchosma::verifier {
namespace {

bool same_controllers(const std::vector<ControllerSpec>& a, const std::vector<ControllerSpec>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_controller(a[i], b[i])) return false;
  return true;
}

void aggregate(ComparisonRow& row, const std::vector<std::vector<double>>& ics,
               const std::vector<SimResult>& results, double horizon) {
  const ScenarioOutcome o = summarize_runs(results, horizon);
  row.cases = o.cases;
  row.statuses = o.statuses;
  row.settled_fraction = o.settled_fraction;
  if (o.worst >= 0) {
    row.worst = results[static_cast<std::size_t>(o.worst)];
    row.worst_ic = ics[static_cast<std::size_t>(o.worst)];
  }
  row.worst.trajectory.reset();
  row.peak_u = o.peak_u;
  row.max_total_variation_rate = o.max_total_variation_rate;
  row.max_integral_u2 = o.max_integral_u2;
  if (row.has_estimate) row.disturbance_error = o.disturbance_error;
}

}  // namespace

Comparison run_comparison(const Problem& problem, const std::vector<ComparisonEntry>& entries,
                          const SimOptions& sim, int threads, const WorstCase* verified,
                          const std::atomic<bool>* stop, const UniformityOptions* uniformity,
                          const UniformityStudy* verified_uniformity) {
  struct Planned {
    ComparisonRow row;
    bool reuse = false;             // the verifier's cases
    bool reuse_uniformity = false;  // the verifier's T(R) study
  };
  std::vector<Planned> plan;
  const std::vector<ControllerSpec>& file =
      problem.file_controllers.empty() ? problem.controllers : problem.file_controllers;
  auto add = [&](std::string label, std::string source, const std::vector<ControllerSpec>& specs) {
    Planned p;
    p.row.label = std::move(label);
    p.row.source = std::move(source);
    p.row.controllers = specs;
    const bool verified_controllers = same_controllers(specs, problem.controllers);
    p.reuse = verified != nullptr && verified_controllers;
    p.reuse_uniformity = verified_uniformity != nullptr && verified_controllers;
    p.row.reused = p.reuse;
    plan.push_back(std::move(p));
  };
  add(file.empty() ? "problem" : file[0].kind + " (problem)", "problem", file);
  if (!same_controllers(file, problem.controllers))
    add(problem.controllers.empty() ? "tuned" : problem.controllers[0].kind + " (tuned)", "tuned", problem.controllers);
  for (const auto& e : entries) add(e.label, e.example_gains ? "registry example" : "table", e.controllers);

  Comparison out;
  const auto ics = problem.scenario.initial_conditions();
  if (!problem.scenario.ics.empty()) out.figure_ic = problem.scenario.ics.front();
  else if (verified != nullptr && !verified->worst.ic.empty()) out.figure_ic = verified->worst.ic;
  else if (!ics.empty()) out.figure_ic = ics.back();

  std::vector<BatchJob> jobs;
  for (const auto& ic : ics) jobs.push_back(BatchJob{ic, nullptr});
  SimOptions rec = sim;
  rec.record_trajectory = true;
  rec.output_rate = std::min(1000.0, 4000.0 / sim.horizon);
  SimOptions plain = sim;
  plain.record_trajectory = false;

  for (Planned& p : plan) {
    ComparisonRow& row = p.row;
    if (stop && stop->load()) {
      row.error = "interrupted";
      out.rows.push_back(std::move(row));
      continue;
    }
    Problem variant = problem;
    variant.controllers = row.controllers;
    try {
      const ClosedLoop loop = make_closed_loop(variant);
      for (const auto& c : loop.controllers) {
        row.laws.push_back(c->describe());
        row.continuous = row.continuous && c->is_continuous();
        // The simulation measures sup |(−v) − F| on laws with the u0 + u_D split (SimResult).
        std::vector<double> z(static_cast<std::size_t>(c->internal_dim()), 0.0);
        if (c->super_twisting() != nullptr && c->disturbance_estimate(z.data())) row.has_estimate = true;
      }
      std::vector<std::vector<double>> case_ics;
      std::vector<SimResult> results;
      if (p.reuse) {
        for (const auto* part : {&verified->grid, &verified->explicit_ics})
          for (const CaseResult& c : *part) {
            case_ics.push_back(c.ic);
            results.push_back(c.result);
          }
      } else if (!jobs.empty()) {
        results = simulate_batch(loop, jobs, plain, threads).results;
        case_ics = ics;
      }
      aggregate(row, case_ics, results, sim.horizon);
      if (!out.figure_ic.empty()) {
        SimResult r = simulate(loop, out.figure_ic, rec);
        if (r.trajectory) row.trajectory = std::move(*r.trajectory);
      }
      if (p.reuse_uniformity && uniformity != nullptr) {
        row.uniformity = *verified_uniformity;
      } else if (uniformity != nullptr) {
        UniformityOptions uo = *uniformity;
        uo.threads = threads;
        uo.stop = stop;
        uo.stage = "comparison: T(R) of " + row.label;
        if (uo.progress) uo.progress(uo.stage, 0.0);
        row.uniformity = uniformity_study(variant, row.controllers, loop, plain, uo);
      }
    } catch (const std::exception& e) {
      row.error = e.what();
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

nlohmann::json to_json(const Comparison& c) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ComparisonRow& row : c.rows) {
    nlohmann::json specs = nlohmann::json::array();
    for (const ControllerSpec& s : row.controllers) {
      nlohmann::json js = {{"kind", s.kind}};
      if (!s.variant.empty()) js["variant"] = s.variant;
      if (!s.phi2.empty()) js["phi2"] = s.phi2;
      for (const auto& [key, v] : s.params) js[key] = v;
      specs.push_back(js);
    }
    nlohmann::json j = {{"label", row.label},         {"source", row.source},
                        {"controllers", specs},       {"laws", row.laws},
                        {"continuous", row.continuous}, {"has_estimate", row.has_estimate}};
    if (!row.error.empty()) {
      j["error"] = row.error;
    } else {
      j["settling_time"] = settling_json(row.worst);
      j["entered_at"] = entered_json(row.worst);
      j["status"] = std::string(to_string(row.worst.status));
      j["ic"] = row.worst_ic;
      j["cases"] = row.cases;
      j["settled_fraction"] = row.settled_fraction;
      j["statuses"] = row.statuses;
      j["peak_u"] = row.peak_u;
      j["max_total_variation_rate"] = row.max_total_variation_rate;
      j["max_integral_u2"] = row.max_integral_u2;
      j["disturbance_error_after_settling"] = value_or_null(row.disturbance_error);
      j["uniformity"] = row.uniformity ? to_json(*row.uniformity) : nlohmann::json(nullptr);
    }
    rows.push_back(j);
  }
  return {{"figure_ic", c.figure_ic}, {"rows", rows}};
}

std::string format_comparison(const Comparison& c) {
  std::string out = "  comparison (grid + ics; worst settling time, peak |u|, total variation per s):\n";
  for (const ComparisonRow& row : c.rows) {
    if (!row.error.empty()) {
      out += fmt::format("    {:<24} could not run: {}\n", row.label, row.error);
      continue;
    }
    out += fmt::format("    {:<24} {:<28} peak |u| {:<10.4g} TV/s {:<10.4g}{}\n", row.label,
                       row.worst.settling_time ? fmt::format("{:.4g} s", *row.worst.settling_time)
                                               : fmt::format("{} ({:.0f}% settled)", to_string(row.worst.status),
                                                             100 * row.settled_fraction),
                       row.peak_u, row.max_total_variation_rate,
                       row.source == "registry example" ? " (registry example gains)" : "");
  }
  bool any_study = false;
  for (const ComparisonRow& row : c.rows) any_study = any_study || row.uniformity.has_value();
  if (!any_study) return out;
  out += "  comparison T(R) (the uniformity study of each row):\n";
  for (const ComparisonRow& row : c.rows) {
    if (row.uniformity) out += fmt::format("    {:<24} {} — {}\n", row.label, to_string(row.uniformity->verdict), row.uniformity->law);
  }
  return out;
}

}  // namespace uchosma::verifier
