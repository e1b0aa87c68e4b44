// Ipopt back end (backends.hpp): local refinement on the epigraph reformulation of the min–max,
//   min τ  s.t.  J_j(u) − τ ≤ 0 (every active case j),  g_c(u) ≤ 0,  0 ≤ u ≤ 1,
// with J_j the objective's smooth per-case surrogates. Jacobians by forward differences (step
// kStep in u, backwards at the upper bound); Hessian by limited-memory quasi-Newton. No C++
// exception crosses Ipopt: callbacks catch EvaluationStop, return false, and the iteration
// callback stops the solve; run_ipopt rethrows afterwards.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "backends_internal.hpp"

namespace uchosma::tuner::detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kStep = 1e-3;

class EpigraphNlp final : public Ipopt::TNLP {
 public:
  EpigraphNlp(Evaluator& ev, std::vector<double> u0)
      : ev_(ev), u0_(std::move(u0)), d_(static_cast<Index>(u0_.size())),
        cases_(ev.objective().num_cases()), cons_(ev.objective().num_constraints()) {}

  std::optional<EvaluationStop> stop;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = d_ + 1;
    m = cases_ + cons_;
    nnz_jac_g = m * n;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < d_; ++i) x_l[i] = 0.0, x_u[i] = 1.0;
    x_l[n - 1] = -1e19;
    x_u[n - 1] = 1e19;
    for (Index j = 0; j < m; ++j) g_l[j] = -1e19, g_u[j] = 0.0;
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < d_; ++i) x[i] = u0_[static_cast<std::size_t>(i)];
    const Evaluation* e = eval(x);
    double tau = 0.0;
    if (e)
      for (double c : e->cases) tau = std::max(tau, c);
    x[n - 1] = tau * 1.01 + 1e-9;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj) override {
    obj = x[n - 1];
    return true;
  }
  bool eval_grad_f(Index n, const Number*, bool, Number* g) override {
    for (Index i = 0; i < n; ++i) g[i] = 0.0;
    g[n - 1] = 1.0;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    const Evaluation* e = eval(x);
    if (!e) return false;
    fill(*e, x[n - 1], g);
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      for (Index j = 0; j < m; ++j)
        for (Index i = 0; i < n; ++i) iRow[j * n + i] = j, jCol[j * n + i] = i;
      return true;
    }
    const Evaluation* base = eval(x);
    if (!base) return false;
    std::vector<double> g0(static_cast<std::size_t>(m)), g1(static_cast<std::size_t>(m));
    fill(*base, x[n - 1], g0.data());
    std::vector<double> xs(x, x + n);
    for (Index i = 0; i < d_; ++i) {
      const double h = xs[static_cast<std::size_t>(i)] + kStep <= 1.0 ? kStep : -kStep;
      xs[static_cast<std::size_t>(i)] += h;
      const Evaluation* e = eval(xs.data());
      xs[static_cast<std::size_t>(i)] = x[i];
      if (!e) return false;
      fill(*e, x[n - 1], g1.data());
      for (Index j = 0; j < m; ++j)
        values[j * n + i] = (g1[static_cast<std::size_t>(j)] - g0[static_cast<std::size_t>(j)]) / h;
    }
    for (Index j = 0; j < m; ++j) values[j * n + d_] = j < cases_ ? -1.0 : 0.0;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {}
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !stop.has_value();
  }

 private:
  const Evaluation* eval(const Number* x) {
    if (stop) return nullptr;
    try {
      return &ev_.evaluate(std::vector<double>(x, x + d_));
    } catch (const EvaluationStop& s) {
      stop = s;
      return nullptr;
    }
  }
  void fill(const Evaluation& e, double tau, Number* g) const {
    for (Index j = 0; j < cases_; ++j) g[j] = e.cases[static_cast<std::size_t>(j)] - tau;
    for (Index c = 0; c < cons_; ++c) g[cases_ + c] = e.constraints[static_cast<std::size_t>(c)];
  }

  Evaluator& ev_;
  std::vector<double> u0_;
  Index d_, cases_, cons_;
};

}  // namespace

StageOutcome run_ipopt(Evaluator& ev, const std::vector<double>& u0, long long budget) {
  Ipopt::SmartPtr<EpigraphNlp> nlp = new EpigraphNlp(ev, u0);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetNumericValue("tol", 1e-4);
  const long long per_iteration = static_cast<long long>(u0.size()) + 2;
  app->Options()->SetIntegerValue("max_iter", static_cast<Index>(std::max<long long>(1, budget / per_iteration)));
  if (app->Initialize() != Ipopt::Solve_Succeeded) return {"ipopt: initialisation failed", StageStop::other};
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  if (nlp->stop) {
    if (nlp->stop->reason == EvaluationStop::Reason::interrupted) throw *nlp->stop;
    return {"ipopt: evaluation budget spent", StageStop::budget};
  }
  const StageStop kind = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level
                             ? StageStop::converged
                         : status == Ipopt::Maximum_Iterations_Exceeded ? StageStop::budget
                                                                        : StageStop::other;
  return {fmt::format("ipopt: status {}{}", static_cast<int>(status),
                      kind == StageStop::converged ? " (converged: tol 1e-4)"
                      : kind == StageStop::budget  ? " (iteration limit, not converged)"
                                                   : ""),
          kind};
}

}  // namespace uchosma::tuner::detail
