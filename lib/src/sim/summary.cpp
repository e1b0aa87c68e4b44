#include "uchosma/sim/summary.hpp"

#include <algorithm>
#include <cmath>

namespace uchosma {

int severity(SimStatus s) {
  switch (s) {
    case SimStatus::singular_input: return 4;
    case SimStatus::diverged: return 3;
    case SimStatus::work_limit: return 2;
    case SimStatus::not_settled: return 1;
    case SimStatus::settled: return 0;
  }
  return 3;
}

bool worse_outcome(const SimResult& a, const SimResult& b) {
  const int sa = severity(a.status), sb = severity(b.status);
  if (sa != sb) return sa > sb;
  return sa == 0 && a.settling_time.value_or(0.0) > b.settling_time.value_or(0.0);
}

double time_run(const SimResult& r, double horizon) { return r.t_end > 0 ? r.t_end : horizon; }

double total_variation_rate(const SimResult& r, double horizon) {
  return r.total_variation / time_run(r, horizon);
}

namespace {

/// max(acc, v) that keeps acc when v is NaN.
double max_number(double acc, double v) { return v > acc ? v : acc; }

}  // namespace

ScenarioOutcome summarize_runs(const std::vector<const SimResult*>& runs, double horizon,
                               std::size_t counted) {
  ScenarioOutcome out;
  bool unsettled = false;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const SimResult& r = *runs[i];
    const bool settled = r.status == SimStatus::settled;
    if (i < counted) {
      ++out.cases;
      out.statuses[std::string(to_string(r.status))]++;
      if (settled) {
        ++out.settled;
        out.disturbance_error = max_number(out.disturbance_error.value_or(0.0), r.disturbance_error_after_settling);
      }
    }
    if (out.worst < 0 || worse_outcome(r, *runs[static_cast<std::size_t>(out.worst)])) out.worst = static_cast<int>(i);
    if (settled) out.worst_settling_time = max_number(out.worst_settling_time, r.settling_time.value_or(horizon));
    else unsettled = true;
    if (!std::isnan(r.peak_u) && (out.peak_u_index < 0 || r.peak_u > out.peak_u)) {
      out.peak_u = r.peak_u;
      out.peak_u_index = static_cast<int>(i);
    }
    out.max_total_variation_rate = max_number(out.max_total_variation_rate, total_variation_rate(r, horizon));
    out.max_integral_u2 = max_number(out.max_integral_u2, r.integral_u2);
  }
  if (unsettled) out.worst_settling_time = std::numeric_limits<double>::infinity();
  out.settled_fraction = out.cases > 0 ? static_cast<double>(out.settled) / static_cast<double>(out.cases) : 0.0;
  return out;
}

ScenarioOutcome summarize_runs(const std::vector<SimResult>& runs, double horizon) {
  std::vector<const SimResult*> p;
  p.reserve(runs.size());
  for (const SimResult& r : runs) p.push_back(&r);
  return summarize_runs(p, horizon);
}

std::optional<RunsRatePeak> lumped_rate_peak(const std::vector<const SimResult*>& runs) {
  std::optional<RunsRatePeak> out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i]->lumped_rate;
    if (!r || r->x.empty()) continue;
    if (!out) out.emplace();
    ++out->runs;
    if (out->index >= 0 && !(r->value > out->peak.value)) continue;
    out->peak = *r;
    out->index = static_cast<int>(i);
  }
  return out;
}

}  // namespace uchosma
