// Time tables (Expression::time_table, TimeTable): a time-only expression's values on the engines'
// grid, computed once and shared by every run, block and thread. They must be what at_time gives
// at the same t bit for bit (the expected values come from a twin Expression of the same text,
// which has no table and so evaluates directly, and from the closed form), end where the
// evaluation throws so that the caller throws the same error at the same step, and leave every
// engine's results unchanged (tables switched off by Expression::set_time_tables_enabled, with
// the count of table reads proving that the table path did run).
//
// muparser 2.3.3 (the version this project builds with) throws at no evaluation: sqrt, log, ...
// outside their domain give NaN or ±inf. Such expressions are tabulated like any other (their
// NaN bits included), and the throwing case is exercised with an evaluator that throws.
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "shipped_problems.hpp"
#include "sanitized_build.hpp"
#include "sim/simd_cpu.hpp"
#include "uchosma/expr/expression.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Tables on and the read count reset at the start of a test, tables on again at its end.
class TimeTables : public ::testing::Test {
 protected:
  void SetUp() override {
    Expression::set_time_tables_enabled(true);
    Expression::count_time_table_reads(true);
    Expression::reset_time_table_reads();
  }
  void TearDown() override {
    Expression::set_time_tables_enabled(true);
    Expression::count_time_table_reads(false);
  }
};

// Every point of the table equals the twin's at_time there, bit for bit.
void expect_table_is_at_time(const std::string& text, const TimeGrid& grid) {
  const Expression e(text, 0), twin(text, 0);
  const auto table = e.time_table(grid);
  ASSERT_TRUE(table) << text;
  ASSERT_EQ(table->valid(), grid.K + 1) << text;
  long long bad = 0;
  for (long long k = 0; k <= grid.K; ++k) {
    double v = 0.0;
    ASSERT_TRUE(table->get(k, &v)) << text << " k " << k;
    if (bits(v) != bits(twin.at_time(grid.t(k)))) ++bad;
  }
  EXPECT_EQ(bad, 0) << text << " on h = " << grid.h << ", T = " << grid.T;
  double v = 0.0;
  EXPECT_FALSE(table->get(grid.K + 1, &v));
  EXPECT_FALSE(table->get(-1, &v));
}

TEST_F(TimeTables, EveryPointIsAtTimeBitForBit) {
  const std::vector<std::string> texts = {"2 + 4*sin(t/2) + 0.6*sin(10*t)", "sin(t)^2", "2*cos(2*t)",
                                          "t^3 - exp(-t)", "(t > 0.3) ? 1 : -t", "sqrt(t - 0.5)",
                                          "log(1 - t)"};
  // 0.7 / 0.003 = 233.3: K = 234 and the last step is 0.001 long, not h.
  const TimeGrid shorter_last(0.7, 0.003);
  ASSERT_EQ(shorter_last.K, 234);
  EXPECT_NEAR(shorter_last.step(shorter_last.K - 1), 0.001, 1e-12);
  for (const std::string& text : texts) {
    expect_table_is_at_time(text, TimeGrid(1.0, 1e-3));
    expect_table_is_at_time(text, shorter_last);
    expect_table_is_at_time(text, TimeGrid(2.0, testing::full_or_light(1e-5, 1e-4)));
  }
}

TEST_F(TimeTables, ValuesAreTheClosedForm) {
  const Expression d("2 + 4*sin(t/2) + 0.6*sin(10*t)", 0);
  const TimeGrid grid(0.7, 0.003);
  const auto table = d.time_table(grid);
  ASSERT_TRUE(table);
  for (long long k = 0; k <= grid.K; ++k) {
    const double t = grid.t(k);
    double v = 0.0;
    ASSERT_TRUE(table->get(k, &v));
    EXPECT_DOUBLE_EQ(v, 2 + 4 * std::sin(t / 2) + 0.6 * std::sin(10 * t)) << t;
  }
  // NaN and infinity where log(1 − t) leaves its domain, as at_time gives them.
  const Expression l("log(1 - t)", 0);
  const TimeGrid g2(2.0, 0.25);
  const auto lt = l.time_table(g2);
  ASSERT_TRUE(lt);
  double v = 0.0;
  ASSERT_TRUE(lt->get(4, &v));  // t = 1
  EXPECT_TRUE(std::isinf(v) && v < 0);
  ASSERT_TRUE(lt->get(6, &v));  // t = 1.5
  EXPECT_TRUE(std::isnan(v));
}

TEST_F(TimeTables, FindReadsExactlyTheGridPoints) {
  const Expression e("sin(t)^2", 0);
  const TimeGrid grid(0.7, 0.003);
  const auto table = e.time_table(grid);
  ASSERT_TRUE(table);
  for (long long k : {0LL, 1LL, 117LL, grid.K - 1, grid.K}) {
    double v = 0.0, w = 0.0;
    ASSERT_TRUE(table->find(grid.t(k), &v)) << k;
    ASSERT_TRUE(table->get(k, &w));
    EXPECT_EQ(bits(v), bits(w)) << k;
  }
  double v = 0.0;
  const double t5 = grid.t(5);
  EXPECT_FALSE(table->find(t5 + 0.5 * grid.h, &v));
  EXPECT_FALSE(table->find(std::nextafter(t5, 1.0), &v));
  EXPECT_FALSE(table->find(std::nextafter(t5, 0.0), &v));
  EXPECT_FALSE(table->find(-grid.h, &v));
  EXPECT_FALSE(table->find(-0.0, &v));  // not t(0) = +0: a function may tell them apart
  EXPECT_FALSE(table->find(grid.T + grid.h, &v));
  EXPECT_FALSE(table->find(std::nan(""), &v));
  EXPECT_FALSE(table->find(0.701, &v));  // the last step is shorter: no point K·h past T
}

TEST_F(TimeTables, AtTimeReadsTheTableAtItsGridPoints) {
  const Expression e("2*cos(2*t) + t", 0), twin("2*cos(2*t) + t", 0);
  const TimeGrid grid(0.7, 0.003);
  ASSERT_TRUE(e.time_table(grid));
  Expression::reset_time_table_reads();
  for (long long k = 0; k <= grid.K; ++k) EXPECT_EQ(bits(e.at_time(grid.t(k))), bits(twin.at_time(grid.t(k))));
  EXPECT_EQ(Expression::time_table_reads(), grid.K + 1);
  // Off the grid, and with tables off, at_time evaluates directly.
  Expression::reset_time_table_reads();
  EXPECT_EQ(e.at_time(0.0015), twin.at_time(0.0015));
  Expression::set_time_tables_enabled(false);
  EXPECT_EQ(e.at_time(grid.t(7)), twin.at_time(grid.t(7)));
  EXPECT_FALSE(e.time_table(grid));
  EXPECT_EQ(Expression::time_table_reads(), 0);
}

TEST_F(TimeTables, OnlyExpressionsOfTimeAloneWithinTheCap) {
  const TimeGrid grid(1.0, 1e-3);
  EXPECT_FALSE(Expression("x1 + t", 1).time_table(grid));
  EXPECT_FALSE(Expression("3*2", 0).time_table(grid));
  EXPECT_FALSE(Expression().time_table(grid));
  EXPECT_FALSE(Expression("t + a", 0, {"a"}).time_table(grid));
  EXPECT_TRUE(Expression("t", 0).time_table(grid));
  // 10⁷ + 1 points are 80 MB, over the cap: no table, and nothing is evaluated for one.
  const TimeGrid fine(1.0, 1e-7);
  ASSERT_GT(static_cast<double>(fine.K + 1) * sizeof(double), static_cast<double>(Expression::kTimeTableBytes));
  EXPECT_FALSE(Expression("sin(t)", 0).time_table(fine));
}

TEST_F(TimeTables, OneTablePerGridSharedUntilEvicted) {
  const Expression e("sin(t)", 0);
  const auto a = e.time_table(TimeGrid(1.0, 1e-3));
  ASSERT_TRUE(a);
  EXPECT_EQ(e.time_table(TimeGrid(1.0, 1e-3)), a);  // the same table, not a rebuilt one
  const Expression copy = e;                        // copies share it
  EXPECT_EQ(copy.time_table(TimeGrid(1.0, 1e-3)), a);
  std::shared_ptr<const TimeTable> two;
  for (std::size_t i = 1; i < Expression::kKeptTimeTables; ++i) {
    const auto t = e.time_table(TimeGrid(1.0 + static_cast<double>(i), 1e-3));
    if (i == 1) two = t;
  }
  EXPECT_EQ(e.time_table(TimeGrid(1.0, 1e-3)), a);  // kKeptTimeTables grids: all kept
  EXPECT_EQ(e.time_table(TimeGrid(2.0, 1e-3)), two);
  e.time_table(TimeGrid(1.0, 1e-3));  // asked for again: now the most recent
  e.time_table(TimeGrid(9.0, 1e-3));  // one more grid evicts the least recent, T = 3
  EXPECT_EQ(e.time_table(TimeGrid(1.0, 1e-3)), a);
  EXPECT_EQ(e.time_table(TimeGrid(2.0, 1e-3)), two);
  const auto three = e.time_table(TimeGrid(3.0, 1e-3));
  ASSERT_TRUE(three);
  EXPECT_EQ(three->grid().T, 3.0);
  EXPECT_EQ(Expression::time_table_reads(), 0);  // building and finding tables reads none
  // Same T, another h: another grid.
  EXPECT_NE(e.time_table(TimeGrid(1.0, 2e-3)), a);
}

// An evaluator that throws at t > 0.5, as sqrt(0.5 − t) would under a muparser built to throw on
// domain errors.
struct ThrowsPastHalf {
  int* calls;
  double operator()(double t) const {
    ++*calls;
    if (t > 0.5) throw std::domain_error(std::string("sqrt of a negative number at t = ") + std::to_string(t));
    return std::sqrt(0.5 - t);
  }
};

TEST_F(TimeTables, AThrowingEvaluationEndsTheTableAndThrowsAtTheSameStep) {
  const TimeGrid grid(0.7, 0.003);
  // The direct path: the first step that throws, and its message.
  int direct_calls = 0;
  const ThrowsPastHalf direct{&direct_calls};
  long long direct_k = -1;
  std::string direct_msg;
  for (long long k = 0; k <= grid.K && direct_k < 0; ++k) {
    try {
      direct(grid.t(k));
    } catch (const std::domain_error& e) {
      direct_k = k;
      direct_msg = e.what();
    }
  }
  ASSERT_EQ(direct_k, 167);  // t = 0.501 is the first point past 0.5
  int build_calls = 0;
  const TimeTable table(grid, ThrowsPastHalf{&build_calls});
  EXPECT_EQ(table.valid(), direct_k);
  EXPECT_EQ(build_calls, direct_k + 1);  // nothing evaluated after the throw
  // The engines' read: the table where it has a value, else the evaluation itself.
  int engine_calls = 0;
  const ThrowsPastHalf eval{&engine_calls};
  long long thrown_k = -1;
  std::string thrown_msg;
  for (long long k = 0; k <= grid.K && thrown_k < 0; ++k) {
    try {
      double v = 0.0;
      if (!table.get(k, &v)) v = eval(grid.t(k));
      EXPECT_EQ(bits(v), bits(std::sqrt(0.5 - grid.t(k)))) << k;
    } catch (const std::domain_error& e) {
      thrown_k = k;
      thrown_msg = e.what();
    }
  }
  EXPECT_EQ(thrown_k, direct_k);
  EXPECT_EQ(thrown_msg, direct_msg);
  EXPECT_EQ(engine_calls, 1);  // only the failing step was evaluated again
  double v = 0.0;
  EXPECT_FALSE(table.find(grid.t(direct_k), &v));
  EXPECT_TRUE(table.find(grid.t(direct_k - 1), &v));
}

TEST_F(TimeTables, TwoThreadsAtOnceShareOneTable) {
  const std::string text = "2 + 4*sin(t/2) + 0.6*sin(10*t)";
  const Expression e(text, 0), twin(text, 0);
  const TimeGrid grid(2.0, testing::full_or_light(1e-5, 1e-4));
  std::vector<double> expected;
  expected.reserve(static_cast<std::size_t>(grid.K + 1));
  for (long long k = 0; k <= grid.K; ++k) expected.push_back(twin.at_time(grid.t(k)));
  std::shared_ptr<const TimeTable> got[2];
  long long bad[2] = {0, 0};
  std::atomic<int> ready{0}, read{0};
  auto work = [&](int w) {
    ready.fetch_add(1);
    while (ready.load() < 2) std::this_thread::yield();  // both ask for the table at once
    got[w] = e.time_table(grid);
    // Through at_time (the scalar engines' read), from the end for one thread.
    for (long long i = 0; i <= grid.K; ++i) {
      const long long k = w == 0 ? i : grid.K - i;
      if (bits(e.at_time(grid.t(k))) != bits(expected[static_cast<std::size_t>(k)])) ++bad[w];
    }
    // Other grids asked for by both at once (evictions while the other thread builds or reads),
    // once both have read the table.
    read.fetch_add(1);
    while (read.load() < 2) std::this_thread::yield();
    for (int g = 0; g < 6; ++g) {
      e.time_table(TimeGrid(0.1 * (g + 1) + w, 1e-3));
      const double t = 0.003 * g;
      if (bits(e.at_time(t)) != bits(twin.at_time(t))) ++bad[w];
    }
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  ASSERT_TRUE(got[0]);
  EXPECT_EQ(got[0], got[1]);
  EXPECT_EQ(bad[0], 0);
  EXPECT_EQ(bad[1], 0);
  EXPECT_GE(Expression::time_table_reads(), 2 * (grid.K + 1));  // every read of the loops hit it
}

// ---- the engines: the same results with tables and without ---------------------------------

using testing::shipped;

using testing::shipped_with_d;


struct EngineCase {
  std::string problem, d;  // d: "" = the problem's
  SimulationMethod method;
  bool vector_lanes;
  double horizon, step;
};

std::string name_of(const EngineCase& c) {
  const char* m = c.method == SimulationMethod::euler      ? "euler"
                  : c.method == SimulationMethod::implicit ? "implicit"
                                                           : "sampled";
  std::string s = c.problem;
  if (!c.d.empty()) s += std::string(" d = ") + c.d;
  s += std::string(" ") + m + (c.vector_lanes ? " lanes" : " scalar");
  s += std::string(" T = ") + std::to_string(c.horizon);
  return s;
}

// The batch of a few starts with tables and without; with tables, the count of table reads shows
// that the engine read them (so the comparison is not of the direct path with itself).
void expect_tables_change_nothing(const EngineCase& c) {
  const Problem p = c.d.empty() ? shipped(c.problem) : shipped_with_d(c.problem, c.d);
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = c.method;
  o.settings.step = c.step;
  o.horizon = c.horizon;
  o.vector_lanes = c.vector_lanes;
  o.lumped_rate = true;
  std::vector<BatchJob> jobs;
  jobs.reserve(5);
  const auto& box = p.scenario.ic_box;
  for (int i = 0; i < 5; ++i) {
    std::vector<double> ic;
    ic.reserve(box.size());
    for (std::size_t d = 0; d < box.size(); ++d) {
      const double f = std::fmod(0.37 * (i + 1) * (d + 1.3), 1.0);
      ic.push_back(box[d].first + (box[d].second - box[d].first) * f);
    }
    jobs.push_back({ic, nullptr});
  }
  const std::string what = name_of(c);
  Expression::set_time_tables_enabled(false);
  Expression::reset_time_table_reads();
  const BatchSummary direct = simulate_batch(loop, jobs, o, 2);
  EXPECT_EQ(Expression::time_table_reads(), 0) << what;
  Expression::set_time_tables_enabled(true);
  const BatchSummary tabled = simulate_batch(loop, jobs, o, 2);
  // At least one read per step of the first job (each step reads r, r', r'', d or f, g, d).
  EXPECT_GE(Expression::time_table_reads(), tabled.results[0].steps) << what;
  ASSERT_EQ(direct.results.size(), tabled.results.size());
  const SimEngine engine = c.method == SimulationMethod::sampled ? SimEngine::sampled
                           : c.vector_lanes                      ? SimEngine::vector_lanes
                                                                 : SimEngine::scalar_fixed_step;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(tabled.results[i].engine, engine) << what << " job " << i;
    testing::expect_same_results(direct.results[i], tabled.results[i], what + " job " + std::to_string(i));
  }
}

TEST_F(TimeTables, TheEnginesGiveTheSameResultsWithAndWithout) {
  const double T = testing::full_or_light(3.0, 1.0);
  std::vector<EngineCase> cases;
  cases.reserve(17);
  for (bool lanes : {true, false}) {
    if (lanes && !testing::cpu_runs_simd()) continue;  // the scalar cases still run
    for (SimulationMethod m : {SimulationMethod::euler, SimulationMethod::implicit}) {
      cases.push_back({"robot_arm", "", m, lanes, T, 1e-3});
      cases.push_back({"robot_arm", "", m, lanes, T + 0.0007, 1e-3});  // the last step shorter
      // NaN from t = 0.8 on (and -inf at 0.8): the runs stop there, at the same step.
      cases.push_back({"robot_arm", "log(0.8 - t)", m, lanes, T, 1e-3});
      cases.push_back({"chain3", "", m, lanes, T, 1e-3});
    }
  }
  cases.push_back({"robot_arm", "", SimulationMethod::sampled, false, T, 2.5e-4});
  for (const EngineCase& c : cases) expect_tables_change_nothing(c);
}

}  // namespace
}  // namespace uchosma
