// NLopt back end (backends.hpp). No C++ exception crosses NLopt's C core: the callbacks catch
// EvaluationStop, force NLopt to stop, and run_nlopt rethrows it after optimize() returned.
#include <nlopt.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <optional>
#include <stdexcept>

#include "backends_internal.hpp"

namespace uchosma::tuner::detail {
namespace {

struct Context {
  Evaluator* ev;
  std::optional<EvaluationStop> stop;
};

double objective_cb(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  (void)grad;  // derivative-free algorithms only
  try {
    return c->ev->evaluate(std::vector<double>(x, x + n)).value;
  } catch (const EvaluationStop& s) {
    c->stop = s;
    throw nlopt::forced_stop();
  }
}

void constraints_cb(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  (void)grad;
  try {
    const Evaluation& e = c->ev->evaluate(std::vector<double>(x, x + n));
    for (unsigned i = 0; i < m; ++i) result[i] = e.constraints[i];
  } catch (const EvaluationStop& s) {
    c->stop = s;
    throw nlopt::forced_stop();
  }
}

const std::map<std::string, nlopt::algorithm>& algorithms() {
  static const std::map<std::string, nlopt::algorithm> a{
      {"GN_DIRECT_L", nlopt::GN_DIRECT_L}, {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
      {"GN_ISRES", nlopt::GN_ISRES},       {"GN_MLSL", nlopt::GN_MLSL},
      {"LN_COBYLA", nlopt::LN_COBYLA},     {"LN_BOBYQA", nlopt::LN_BOBYQA},
      {"LN_SBPLX", nlopt::LN_SBPLX}};
  return a;
}

bool native_constraints(nlopt::algorithm a) { return a == nlopt::LN_COBYLA || a == nlopt::GN_ISRES; }
bool is_local(nlopt::algorithm a) {
  return a == nlopt::LN_COBYLA || a == nlopt::LN_BOBYQA || a == nlopt::LN_SBPLX;
}

// Why NLopt stopped, in words: a stage that ends on its evaluation limit has not converged, and
// a larger --budget may find better gains; one that ends on a tolerance has.
const char* stop_reason(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "stopped";
    case nlopt::STOPVAL_REACHED: return "objective target reached";
    case nlopt::FTOL_REACHED: return "converged: objective tolerance";
    case nlopt::XTOL_REACHED: return "converged: step tolerance";
    case nlopt::MAXEVAL_REACHED: return "evaluation limit, not converged";
    case nlopt::MAXTIME_REACHED: return "time limit, not converged";
    default: return "failed";
  }
}

// A local stage has converged when its steps change the unit-cube gains by less than 1e-4
// (relative). The settling times it minimises are resolved to one tuning step (5e-4 s of a 1 s
// worst case on robot_arm), so finer steps spend evaluations on a piecewise-constant surface:
// at 1e-6 a converged local stage took about 230 evaluations, at 1e-4 about 100-150, which leaves
// evaluations for a second start (tuner/README.md, "The default pipeline").
constexpr double kLocalXtolRel = 1e-4;

nlopt::opt make(nlopt::algorithm a, unsigned d, long long budget, unsigned population) {
  nlopt::opt o(a, d);
  o.set_lower_bounds(std::vector<double>(d, 0.0));
  o.set_upper_bounds(std::vector<double>(d, 1.0));
  if (is_local(a)) {
    o.set_xtol_rel(kLocalXtolRel);
    o.set_initial_step(0.1);
  }
  if (a == nlopt::GN_ISRES && population > 0) o.set_population(population);
  if (a == nlopt::GN_MLSL) {
    nlopt::opt local(nlopt::LN_BOBYQA, d);
    local.set_xtol_rel(1e-3);
    local.set_maxeval(static_cast<int>(std::max<long long>(10, budget / 8)));
    local.set_initial_step(0.05);
    o.set_local_optimizer(local);
  }
  return o;
}

}  // namespace

std::vector<std::string> nlopt_names() {
  std::vector<std::string> n;
  for (const auto& [k, v] : algorithms()) n.push_back("nlopt:" + k);
  return n;
}

StageOutcome run_nlopt(const std::string& algorithm, Evaluator& ev, const std::vector<double>& u0,
                      long long budget, std::uint64_t seed, unsigned population) {
  const auto it = algorithms().find(algorithm);
  if (it == algorithms().end()) throw std::invalid_argument("unknown NLopt algorithm '" + algorithm + "'");
  const unsigned d = static_cast<unsigned>(u0.size());
  const unsigned m = static_cast<unsigned>(ev.objective().num_constraints());
  const bool auglag = m > 0 && !native_constraints(it->second);
  const int maxeval = static_cast<int>(std::min<long long>(budget, 1LL << 30));

  nlopt::opt opt;
  if (auglag) {
    opt = nlopt::opt(nlopt::AUGLAG, d);
    opt.set_lower_bounds(std::vector<double>(d, 0.0));
    opt.set_upper_bounds(std::vector<double>(d, 1.0));
    nlopt::opt sub = make(it->second, d, budget, population);
    // Several outer (multiplier) updates within the budget.
    sub.set_maxeval(static_cast<int>(std::max<long long>(20, budget / 4)));
    opt.set_local_optimizer(sub);
    opt.set_xtol_rel(1e-6);
  } else {
    opt = make(it->second, d, budget, population);
  }
  opt.set_maxeval(maxeval);
  Context ctx{&ev, std::nullopt};
  opt.set_min_objective(objective_cb, &ctx);
  if (m > 0) opt.add_inequality_mconstraint(constraints_cb, &ctx, std::vector<double>(m, 0.0));

  nlopt::srand(seed);
  std::vector<double> x = u0;
  double f = 0.0;
  std::string outcome;
  StageStop kind = StageStop::other;
  try {
    const nlopt::result r = opt.optimize(x, f);
    outcome = fmt::format("nlopt result {} ({})", static_cast<int>(r), stop_reason(r));
    if (r == nlopt::FTOL_REACHED || r == nlopt::XTOL_REACHED) kind = StageStop::converged;
    if (r == nlopt::MAXEVAL_REACHED || r == nlopt::MAXTIME_REACHED) kind = StageStop::budget;
  } catch (const std::exception& e) {
    outcome = e.what();
  }
  if (ctx.stop) {
    if (ctx.stop->reason == EvaluationStop::Reason::interrupted) throw *ctx.stop;
    outcome = "evaluation budget spent";
    kind = StageStop::budget;
  }
  return {fmt::format("{}{}: {}", algorithm, auglag ? " (in AUGLAG)" : "", outcome), kind};
}

}  // namespace uchosma::tuner::detail
