#include "uchosma_tuner/objective.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "uchosma/sim/summary.hpp"
#include "uchosma/theory/hurwitz.hpp"

namespace uchosma::tuner {
namespace {

constexpr double kCap = 1e12;  // finite stand-in for inf/NaN (checkpoints are JSON)

double finite(double v) {
  if (std::isnan(v)) return kCap;
  return std::clamp(v, -kCap, kCap);
}

double scale_of(const std::vector<double>& e0, double eps) {
  double s = eps;
  for (double v : e0) s = std::max(s, std::abs(v));
  return s;
}

}  // namespace

double Evaluation::violation() const {
  double v = 0.0;
  for (double c : constraints) v = std::max(v, c);
  return v;
}

double job_cost(const SimResult& r, double horizon) {
  switch (r.status) {
    case SimStatus::settled:
      return r.settling_time.value_or(horizon);
    case SimStatus::diverged:
    case SimStatus::singular_input:
      return 2.0 * horizon;
    case SimStatus::not_settled:
    case SimStatus::work_limit:
      break;
  }
  const double itae = std::isfinite(r.itae) ? std::max(0.0, r.itae) : kCap;
  const double ref = 0.5 * horizon * horizon;
  return horizon * (1.0 + 0.5 * itae / (itae + ref));
}

double settling_value(double max_cost, int unsettled, std::size_t jobs, double horizon) {
  return max_cost + horizon * unsettled / static_cast<double>(std::max<std::size_t>(1, jobs));
}

SettlingObjective::SettlingObjective(const Problem& problem, const SearchSpace& space,
                                     std::vector<std::vector<double>> active, SimOptions opt,
                                     int threads)
    : problem_(&problem), space_(&space), active_(std::move(active)), opt_(std::move(opt)),
      threads_(threads) {
  if (active_.empty()) throw std::invalid_argument("SettlingObjective: no initial conditions");
  std::string why;
  if (!opt_.IsValid(&why)) throw std::invalid_argument("SettlingObjective: " + why);
  opt_.record_trajectory = false;
  const bool several = space.loop_names().size() > 1 || problem.plant->loops().size() > 1;
  const auto& infos = problem.plant->loops();
  const std::vector<UchosmaGains> start = space.gains(space.start_theta());
  for (std::size_t tl = 0; tl < space.tuned_loops().size(); ++tl) {
    const std::string prefix = several ? space.loop_names()[tl] + "." : "";
    const int n = infos[static_cast<std::size_t>(space.tuned_loops()[tl])].order;
    if (start[tl].nominal.fixed_time()) {  // docs/theory.md §13: the two Hurwitz conditions
      names_.push_back(prefix + "hurwitz_origin");
      names_.push_back(prefix + "hurwitz_infinity");
    } else {
      for (int i = 0; i < n; ++i) names_.push_back(fmt::format("{}gain_dominance[{}]", prefix, i + 1));
      names_.push_back(prefix + "hurwitz");
    }
    if (space.mu_free()) {
      names_.push_back(prefix + "sta_gain_1_mu");
      names_.push_back(prefix + "sta_gain_2_mu");
    }
  }
  n_analytic_ = static_cast<int>(names_.size());
  if (problem.tuning.u_max > 0) names_.push_back("u_max");
  if (problem.tuning.max_total_variation) names_.push_back("total_variation");
}

std::vector<double> SettlingObjective::analytic_constraints(const std::vector<double>& theta) const {
  std::vector<double> g;
  // Theorem 1's residuals (uchosma/theory/residuals.hpp) with the tuner's margins, in the order
  // of the names above; beta_range and beta_recursion (fixed_time) and α's hold by
  // parametrisation, sta_gain_1/2 by the λ box when μ is fixed.
  const ResidualMargins m{kStrictMargin, required_hurwitz_margin()};
  for (const UchosmaGains& gains : space_->gains(theta)) {
    for (const Residual& r : nominal_residuals(gains, m)) g.push_back(finite(r.g));
    if (space_->mu_free()) {
      const auto sta = super_twisting_residuals(gains.sta, problem_->disturbance.Delta, m);
      g.push_back(finite(residual(sta, "sta_gain_1_mu")));
      g.push_back(finite(residual(sta, "sta_gain_2_mu")));
    }
  }
  return g;
}

double SettlingObjective::required_hurwitz_margin() const {
  return std::max(problem_->tuning.hurwitz_margin, 1e-6);
}

void SettlingObjective::set_peak_correction(double rho) {
  if (!(rho > 0.0) || !std::isfinite(rho))
    throw std::invalid_argument(fmt::format("SettlingObjective: peak correction {} must be > 0 and finite", rho));
  peak_correction_ = rho;
}

BatchSummary SettlingObjective::simulate_at(const std::vector<double>& theta,
                                            const std::vector<std::vector<double>>& ics) const {
  Problem p = *problem_;
  p.controllers = space_->specs(theta);
  const ClosedLoop loop = make_closed_loop(p);
  std::vector<BatchJob> jobs;
  jobs.reserve(ics.size());
  for (const auto& e0 : ics) jobs.push_back(BatchJob{e0, nullptr});
  return simulate_batch(loop, jobs, opt_, threads_);
}

Evaluation SettlingObjective::evaluate(const std::vector<double>& u, bool want_residuals) {
  const std::vector<double> theta = space_->from_unit(u);
  Evaluation ev;
  ev.constraints = analytic_constraints(theta);

  Problem p = *problem_;
  p.controllers = space_->specs(theta);
  const ClosedLoop loop = make_closed_loop(p);
  std::vector<BatchJob> jobs;
  for (const auto& e0 : active_) jobs.push_back(BatchJob{e0, nullptr});
  SimOptions opt = opt_;
  if (want_residuals) {  // residuals over the whole horizon
    opt.stop_once_settled = false;
    opt.record_trajectory = true;
    opt.output_rate = 100.0 / opt.horizon;  // ~100 samples per trajectory
  }
  const BatchSummary b = simulate_batch(loop, jobs, opt, threads_);
  ev.simulations = static_cast<long long>(jobs.size());

  const double T = opt.horizon;
  double worst = 0.0;
  int unsettled = 0;
  for (std::size_t j = 0; j < b.results.size(); ++j) {
    const SimResult& r = b.results[j];
    worst = std::max(worst, job_cost(r, T));
    if (r.status != SimStatus::settled) ++unsettled;
    else if (r.t_end < T) ++ev.ended_once_settled;
    const double scale = scale_of(active_[j], opt.eps);
    ev.cases.push_back(finite(std::isfinite(r.itae) ? r.itae / scale : kCap));
    if (want_residuals) {
      const Trajectory& tr = *r.trajectory;
      for (std::size_t k = 0; k < tr.t.size(); ++k) {
        const double dt = k + 1 < tr.t.size() ? tr.t[k + 1] - tr.t[k] : (k > 0 ? tr.t[k] - tr.t[k - 1] : 0.0);
        const double w = std::sqrt(std::max(0.0, tr.t[k] * dt)) / scale;
        for (double e : tr.e[k]) ev.residuals.push_back(finite(w * e));
      }
      // A run that stopped early (diverged) has fewer samples: pad with a large error so the
      // residual vector keeps its length.
      const std::size_t per = static_cast<std::size_t>(std::llround(T * opt.output_rate)) + 1;
      const std::size_t width = active_[j].size();
      for (std::size_t k = tr.t.size(); k < per; ++k)
        for (std::size_t i = 0; i < width; ++i) ev.residuals.push_back(1e3);
    }
  }
  ev.value = finite(settling_value(worst, unsettled, jobs.size(), T));
  ev.peak_u = finite(b.peak_u);
  ev.settled_fraction = b.settled_fraction;
  if (problem_->tuning.u_max > 0)
    ev.constraints.push_back(finite(peak_correction_ * b.peak_u / problem_->tuning.u_max - 1.0));
  if (problem_->tuning.max_total_variation) {  // per second of simulated time, as the verifier reports it
    const double tv = summarize_runs(b.results, T).max_total_variation_rate;
    ev.constraints.push_back(finite(tv / *problem_->tuning.max_total_variation - 1.0));
  }
  if (want_residuals)
    for (double g : ev.constraints) ev.residuals.push_back(10.0 * std::max(0.0, g));
  return ev;
}

// ---- Evaluator --------------------------------------------------------------------------------

void Evaluator::set_objective(Objective* objective, int round) {
  objective_ = objective;
  round_ = round;
  has_best_ = false;
  last_u_.clear();
}

bool better(const Evaluation& a, const Evaluation& b, double feasibility_tolerance) {
  const bool fa = a.violation() <= feasibility_tolerance, fb = b.violation() <= feasibility_tolerance;
  if (fa != fb) return fa;
  if (!fa) return a.violation() < b.violation();
  return a.value < b.value;
}

const Evaluation& Evaluator::evaluate(const std::vector<double>& u, bool want_residuals) {
  if (!last_u_.empty() && u == last_u_ && (!want_residuals || last_residuals_)) return last_eval_;
  if (remaining() <= 0) throw EvaluationStop{EvaluationStop::Reason::budget};
  if (stop_requested()) throw EvaluationStop{EvaluationStop::Reason::interrupted};

  const std::size_t i = log_.size();
  Evaluation ev;
  bool replayed = false;
  if (!replay_diverged_ && i < replay_.size()) {
    const LogEntry& r = replay_[i];
    if (r.round == round_ && r.u == u && (!want_residuals || !r.eval.residuals.empty())) {
      ev = r.eval;
      replayed = true;
      ++replayed_;
    } else {
      replay_diverged_ = true;
    }
  }
  if (!replayed) {
    ev = objective_->evaluate(u, want_residuals);
    simulations_ += ev.simulations;
  }
  if (!has_best_ || better(ev, best_eval_, options_.feasibility_tolerance)) {
    has_best_ = true;
    best_u_ = u;
    best_eval_ = ev;
  }
  LogEntry entry;
  entry.round = round_;
  entry.u = u;
  entry.eval = ev;
  entry.best = best_eval_.value;
  log_.push_back(std::move(entry));
  last_u_ = u;
  last_residuals_ = want_residuals;
  last_eval_ = std::move(ev);
  if (options_.on_evaluation) options_.on_evaluation(evaluations(), last_eval_);
  return last_eval_;
}

}  // namespace uchosma::tuner
