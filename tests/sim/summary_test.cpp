// summarize_runs (uchosma/sim/summary.hpp) on hand-made SimResult lists whose account is known:
// the one outcome order (diverged > work_limit > not_settled > settled, then the later settling
// time; ties to the lowest index), counts, maxima and the total variation per second.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "uchosma/sim/summary.hpp"

namespace uchosma {
namespace {

SimResult run(SimStatus status, std::optional<double> ts = std::nullopt, double t_end = 10.0) {
  SimResult r;
  r.status = status;
  r.settling_time = ts;
  r.t_end = t_end;
  return r;
}

SimResult settled(double ts) { return run(SimStatus::settled, ts); }

TEST(SummarizeRuns, EmptyListHasNoWorstAndZeroFigures) {
  const ScenarioOutcome o = summarize_runs(std::vector<SimResult>{}, 10.0);
  EXPECT_EQ(o.cases, 0);
  EXPECT_EQ(o.settled, 0);
  EXPECT_EQ(o.worst, -1);
  EXPECT_EQ(o.peak_u_index, -1);
  EXPECT_EQ(o.settled_fraction, 0.0);
  EXPECT_EQ(o.worst_settling_time, 0.0);
  EXPECT_EQ(o.max_total_variation_rate, 0.0);
  EXPECT_EQ(o.max_integral_u2, 0.0);
  EXPECT_TRUE(o.statuses.empty());
  EXPECT_FALSE(o.disturbance_error.has_value());
}

TEST(SummarizeRuns, OutcomeOrderIsDivergedWorkLimitNotSettledSettled) {
  EXPECT_TRUE(worse_outcome(run(SimStatus::diverged), run(SimStatus::work_limit)));
  EXPECT_TRUE(worse_outcome(run(SimStatus::work_limit), run(SimStatus::not_settled)));
  EXPECT_TRUE(worse_outcome(run(SimStatus::not_settled), settled(9.9)));
  EXPECT_FALSE(worse_outcome(settled(9.9), run(SimStatus::not_settled)));
  EXPECT_TRUE(worse_outcome(settled(3.0), settled(2.0)));
  EXPECT_FALSE(worse_outcome(settled(2.0), settled(2.0)));
  // Every status sits in front of the one just below it, wherever it is in the list.
  const std::vector<SimStatus> order = {SimStatus::settled, SimStatus::not_settled, SimStatus::work_limit,
                                        SimStatus::diverged};
  for (std::size_t top = 1; top < order.size(); ++top) {
    std::vector<SimResult> runs;
    for (std::size_t k = 0; k <= top; ++k) runs.push_back(run(order[k], order[k] == SimStatus::settled ? std::optional(5.0) : std::nullopt));
    EXPECT_EQ(summarize_runs(runs, 10.0).worst, static_cast<int>(top)) << "top " << top;
    std::vector<SimResult> reversed(runs.rbegin(), runs.rend());
    EXPECT_EQ(summarize_runs(reversed, 10.0).worst, 0) << "top " << top;
  }
}

TEST(SummarizeRuns, TiesGoToTheLowestIndex) {
  // Settled: the later settling time; equal times keep the first.
  EXPECT_EQ(summarize_runs({settled(2.0), settled(4.0), settled(4.0), settled(1.0)}, 10.0).worst, 1);
  // Two not_settled runs rank equal whatever else differs (no settling time to compare).
  SimResult a = run(SimStatus::not_settled), b = run(SimStatus::not_settled);
  a.itae = 1.0;
  b.itae = 100.0;
  EXPECT_EQ(summarize_runs({settled(1.0), a, b}, 10.0).worst, 1);
  // Equal peaks: the first.
  std::vector<SimResult> p = {settled(1.0), settled(1.0), settled(1.0)};
  p[0].peak_u = 1.0;
  p[1].peak_u = 3.0;
  p[2].peak_u = 3.0;
  const ScenarioOutcome o = summarize_runs(p, 10.0);
  EXPECT_EQ(o.peak_u, 3.0);
  EXPECT_EQ(o.peak_u_index, 1);
}

TEST(SummarizeRuns, CountsStatusesAndTheSettledFraction) {
  const ScenarioOutcome o = summarize_runs({settled(1.0), run(SimStatus::not_settled), settled(3.0),
                                            run(SimStatus::diverged)},
                                           10.0);
  EXPECT_EQ(o.cases, 4);
  EXPECT_EQ(o.settled, 2);
  EXPECT_EQ(o.settled_fraction, 0.5);
  EXPECT_EQ(o.statuses.at("settled"), 2);
  EXPECT_EQ(o.statuses.at("not_settled"), 1);
  EXPECT_EQ(o.statuses.at("diverged"), 1);
  EXPECT_EQ(o.statuses.count("work_limit"), 0u);
  EXPECT_EQ(o.worst, 3);
  EXPECT_EQ(o.worst_settling_time, std::numeric_limits<double>::infinity());
  EXPECT_EQ(summarize_runs({settled(1.0), settled(3.0), settled(2.5)}, 10.0).worst_settling_time, 3.0);
}

TEST(SummarizeRuns, TotalVariationIsPerSecondOfTheTimeRun) {
  std::vector<SimResult> runs = {settled(1.0), run(SimStatus::diverged, std::nullopt, 2.0),
                                 run(SimStatus::diverged, std::nullopt, 0.0)};
  runs[0].total_variation = 10.0;  // over the whole t_end = 10 s: 1 per s
  runs[1].total_variation = 6.0;   // stopped at 2 s: 3 per s (the largest; raw 6 < 10)
  runs[2].total_variation = 4.0;   // no time reported: over the horizon 8 s, 0.5 per s
  EXPECT_EQ(total_variation_rate(runs[0], 8.0), 1.0);
  EXPECT_EQ(total_variation_rate(runs[2], 8.0), 0.5);
  EXPECT_EQ(time_run(runs[2], 8.0), 8.0);
  EXPECT_EQ(summarize_runs(runs, 8.0).max_total_variation_rate, 3.0);
  runs[1].total_variation = 1.0;  // now 0.5 per s: the first run's 1 per s is the largest
  EXPECT_EQ(summarize_runs(runs, 8.0).max_total_variation_rate, 1.0);
}

TEST(SummarizeRuns, DisturbanceErrorIsOverSettledRunsOnly) {
  std::vector<SimResult> runs = {settled(1.0), run(SimStatus::not_settled), settled(2.0)};
  runs[0].disturbance_error_after_settling = 0.1;
  runs[1].disturbance_error_after_settling = 5.0;  // not settled: does not count
  runs[2].disturbance_error_after_settling = 0.3;
  const ScenarioOutcome o = summarize_runs(runs, 10.0);
  ASSERT_TRUE(o.disturbance_error.has_value());
  EXPECT_EQ(*o.disturbance_error, 0.3);
  EXPECT_FALSE(summarize_runs({run(SimStatus::not_settled), run(SimStatus::diverged)}, 10.0).disturbance_error);
}

TEST(SummarizeRuns, UncountedRunsCompeteForTheWorstAndTheMaximaOnly) {
  std::vector<SimResult> runs = {settled(1.0), run(SimStatus::not_settled), run(SimStatus::diverged)};
  runs[2].peak_u = 7.0;
  runs[2].integral_u2 = 4.0;
  runs[2].total_variation = 20.0;
  runs[2].disturbance_error_after_settling = 9.0;
  std::vector<const SimResult*> p = {&runs[0], &runs[1], &runs[2]};
  const ScenarioOutcome o = summarize_runs(p, 10.0, 2);
  EXPECT_EQ(o.cases, 2);
  EXPECT_EQ(o.settled_fraction, 0.5);
  EXPECT_EQ(o.statuses.count("diverged"), 0u);
  EXPECT_EQ(o.worst, 2);
  EXPECT_EQ(o.peak_u_index, 2);
  EXPECT_EQ(o.peak_u, 7.0);
  EXPECT_EQ(o.max_integral_u2, 4.0);
  EXPECT_EQ(o.max_total_variation_rate, 2.0);
}

TEST(SummarizeRuns, NaNNeverWinsAMaximum) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<SimResult> runs = {settled(1.0), settled(1.0)};
  runs[0].peak_u = nan;
  runs[0].total_variation = nan;
  runs[0].integral_u2 = nan;
  runs[1].peak_u = 2.0;
  runs[1].total_variation = 5.0;
  runs[1].integral_u2 = 3.0;
  const ScenarioOutcome o = summarize_runs(runs, 10.0);
  EXPECT_EQ(o.peak_u, 2.0);
  EXPECT_EQ(o.peak_u_index, 1);
  EXPECT_EQ(o.max_total_variation_rate, 0.5);
  EXPECT_EQ(o.max_integral_u2, 3.0);
  const ScenarioOutcome only_nan = summarize_runs({runs[0]}, 10.0);
  EXPECT_EQ(only_nan.peak_u_index, -1);
  EXPECT_EQ(only_nan.peak_u, 0.0);
  EXPECT_FALSE(std::isnan(only_nan.max_total_variation_rate));
}

}  // namespace
}  // namespace uchosma
