// Ceres back end (backends.hpp): local least-squares refinement of the objective's residuals
// (time-weighted state errors at sample times over the active cases, constraint penalties) in
// u ∈ [0, 1]^d, central numeric differentiation. No C++ exception crosses Ceres: the functor
// catches EvaluationStop, reports a failed evaluation and the iteration callback aborts.
#include <ceres/ceres.h>

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "backends_internal.hpp"

namespace uchosma::tuner::detail {
namespace {

struct Residuals {
  Evaluator* ev;
  int d;
  std::size_t count;
  std::optional<EvaluationStop>* stop;

  bool operator()(double const* const* params, double* out) const {
    if (*stop) return false;
    try {
      const Evaluation& e = ev->evaluate(std::vector<double>(params[0], params[0] + d), true);
      if (e.residuals.size() != count) return false;
      std::copy(e.residuals.begin(), e.residuals.end(), out);
      return true;
    } catch (const EvaluationStop& s) {
      *stop = s;
      return false;
    }
  }
};

class StopCallback final : public ceres::IterationCallback {
 public:
  explicit StopCallback(std::optional<EvaluationStop>* stop) : stop_(stop) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return *stop_ ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  std::optional<EvaluationStop>* stop_;
};

}  // namespace

StageOutcome run_ceres(Evaluator& ev, const std::vector<double>& u0, long long budget) {
  const int d = static_cast<int>(u0.size());
  std::optional<EvaluationStop> stop;
  std::size_t count = 0;
  try {
    count = ev.evaluate(u0, true).residuals.size();
  } catch (const EvaluationStop& s) {
    if (s.reason == EvaluationStop::Reason::interrupted) throw;
    return {"ceres: evaluation budget spent", StageStop::budget};
  }
  if (count == 0) return {"ceres: the objective has no residuals", StageStop::other};

  std::vector<double> x = u0;
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-2;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<Residuals, ceres::CENTRAL>(
      new Residuals{&ev, d, count, &stop}, ceres::TAKE_OWNERSHIP, nd);
  cost->AddParameterBlock(d);
  cost->SetNumResiduals(static_cast<int>(count));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, x.data());
  for (int i = 0; i < d; ++i) {
    problem.SetParameterLowerBound(x.data(), i, 0.0);
    problem.SetParameterUpperBound(x.data(), i, 1.0);
  }
  StopCallback callback(&stop);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.max_num_iterations = static_cast<int>(std::max<long long>(1, budget / (2 * d + 2)));
  options.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (stop) {
    if (stop->reason == EvaluationStop::Reason::interrupted) throw *stop;
    return {"ceres: evaluation budget spent", StageStop::budget};
  }
  const StageStop kind = summary.termination_type == ceres::CONVERGENCE ? StageStop::converged
                         : summary.termination_type == ceres::NO_CONVERGENCE ? StageStop::budget
                                                                             : StageStop::other;
  return {"ceres: " + summary.message, kind};
}

}  // namespace uchosma::tuner::detail
