// The uniformity study of every comparison row (README.md "Comparing controllers", docs/theory.md
// §8, §13): on a double integrator, a fixed-time row and a theorem row in one comparison give
// `uniform` and `grows`; the verified controllers' row reuses the verifier's own study; report.json,
// the terminal summary and the report carry each row's study; interruption stops a row's study.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "uchosma/problem/problem_file.hpp"
#include "uchosma_verify/comparison.hpp"
#include "uchosma_verify/report_writer.hpp"
#include "uchosma_verify/verifier.hpp"
#include "verify/report_fixture.hpp"
#include "verify/comparison_rows.hpp"

namespace uchosma::verifier {
namespace {

// The double integrator x1' = x2, x2' = u + sin t (|d/dt sin t| ≤ Δ = 0.5) under UCHOSMA's
// fixed-time variant (docs/theory.md §13: low part k = (5, 6), η = (0.5, 0.5), α = 1/2; high part
// k∞ = (0.1, 0.5), β = 4/3, s² + 0.5 s + 0.1 Hurwitz), compared with the theorem variant of the same
// low part and super-twisting gains ([compare.theorem], written as a user writes it).
Problem fixed_time_vs_theorem() {
  return parse_problem(R"toml(
name = "di_ft_vs_theorem"
[plant]
kind = "chain"
order = 2
[disturbance]
d = "sin(t)"
Delta = 0.5
[controller]
kind = "uchosma"
variant = "fixed_time"
alpha = 0.5
k = [5.0, 6.0]
eta = [0.5, 0.5]
lambda = [6.0, 8.0]
mu = [1.0, 1.0]
k_inf = [0.1, 0.5]
beta = 1.3333333333333333
[compare.theorem]
kind = "uchosma"
variant = "theorem"
alpha = 0.5
k = [5.0, 6.0]
eta = [0.5, 0.5]
lambda = [6.0, 8.0]
mu = [1.0, 1.0]
delta0 = 0.5
[scenario]
ic_box = [[-2.0, 2.0], [-3.0, 3.0]]
grid = [2, 2]
horizon = 15.0
eps = 1e-3
[simulation]
method = "implicit"
step = 5e-4
)toml",
                       "di_ft_vs_theorem.toml");
}

// No Lemma 1 test, no adversarial search: the grid, the uniformity study up to R = 10^5 and the
// comparison only.
VerifyOptions quick() {
  VerifyOptions o;
  o.lemma1 = false;
  o.adversarial_starts = 0;
  o.uniformity_max_exponent = 5;
  o.threads = 2;
  return o;
}

// The theorem variant's linear law at infinity, s² + a2 s + a1 with a_i = k_i η_i^{α_i}
// (α_1 = 1/3, α_2 = 1/2 from α = 1/2 and eq. 13; docs/theory.md §8), and its two real rates.
struct LinearAsymptote {
  double a1 = 5.0 * std::cbrt(0.5), a2 = 6.0 * std::sqrt(0.5);
  double disc() const { return a2 * a2 / 4 - a1; }
  double lambda_min() const { return disc() >= 0 ? a2 / 2 - std::sqrt(disc()) : a2 / 2; }
  double lambda_max() const { return a2 / 2 + std::sqrt(std::max(disc(), 0.0)); }
};

double at_radius(const UniformityStudy& u, double R) {
  for (std::size_t i = 0; i < u.radii.size(); ++i)
    if (u.radii[i] == R) return u.worst.at(i);
  ADD_FAILURE() << "no radius " << R;
  return std::nan("");
}

using fixture::row_of;

TEST(ComparisonUniformity, FixedTimeRowIsUniformAndTheoremRowGrowsInOneComparison) {
  const Problem p = fixed_time_vs_theorem();
  const VerificationResult r = verify_problem(p, quick());
  ASSERT_TRUE(r.comparison);
  ASSERT_EQ(r.comparison->rows.size(), 2u);
  const ComparisonRow& ft = r.comparison->rows[0];
  const ComparisonRow& th = row_of(*r.comparison, "theorem");
  EXPECT_EQ(ft.label, "uchosma (problem)");
  ASSERT_TRUE(ft.error.empty() && th.error.empty()) << ft.error << th.error;
  ASSERT_TRUE(ft.uniformity && th.uniformity);
  const UniformityStudy &f = *ft.uniformity, &t = *th.uniformity;
  EXPECT_EQ(f.verdict, UniformityVerdict::uniform) << f.law << " / " << f.stopped;
  EXPECT_EQ(t.verdict, UniformityVerdict::grows) << t.law << " / " << t.stopped;
  // The same radii R = 10^-2 … 10^5 for both rows, every one settled.
  const std::vector<double> radii{1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e4, 1e5};
  EXPECT_EQ(f.radii, radii);
  EXPECT_EQ(t.radii, radii);
  for (double x : f.worst) EXPECT_TRUE(std::isfinite(x));
  for (double x : t.worst) EXPECT_TRUE(std::isfinite(x));
  EXPECT_EQ(f.directions, t.directions);

  // The theorem row: far from the origin its law is linear with rates λ_min ≤ λ_max, and leaving
  // a ball of radius R for the unit ball along the slowest direction takes at least about
  // ln(R)/λ_max: from R = 1 to 10^5 at least four of those five decades' worth.
  const LinearAsymptote lin;
  EXPECT_NEAR(t.lambda_min, lin.lambda_min(), 1e-9);  // the row's own controllers, not the problem's
  EXPECT_NEAR(t.predicted_slope, std::log(10.0) / lin.lambda_min(), 1e-9);
  const double theorem_rise = at_radius(t, 1e5) - at_radius(t, 1.0);
  EXPECT_GT(theorem_rise, 4.0 * std::log(10.0) / lin.lambda_max());
  // The fixed-time row: no §8 prediction (not linear at infinity), bounded by its largest time,
  // and over the last two decades it gains less than a tenth of what the theorem row gains.
  EXPECT_EQ(f.lambda_min, 0.0);
  EXPECT_DOUBLE_EQ(f.bound, *std::max_element(f.worst.begin(), f.worst.end()));
  const double theorem_last = at_radius(t, 1e5) - at_radius(t, 1e3);
  EXPECT_GT(theorem_last, 2.0 * std::log(10.0) / lin.lambda_max());
  EXPECT_LT(at_radius(f, 1e5) - at_radius(f, 1e3), 0.1 * theorem_last);
  // Their spread over R ≥ 1: the fixed-time row's is smaller than the theorem row's rise.
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < f.radii.size(); ++i)
    if (f.radii[i] >= 1.0) lo = std::min(lo, f.worst[i]), hi = std::max(hi, f.worst[i]);
  EXPECT_LT(hi - lo, theorem_rise);
  EXPECT_LT(f.bound, at_radius(t, 1e5));
}

TEST(ComparisonUniformity, TheVerifiedRowReusesTheVerifiersStudy) {
  const Problem p = fixed_time_vs_theorem();
  const VerificationResult r = verify_problem(p, quick());
  ASSERT_TRUE(r.uniformity && r.comparison);
  const ComparisonRow& ft = r.comparison->rows.at(0);
  EXPECT_TRUE(ft.reused);
  EXPECT_FALSE(row_of(*r.comparison, "theorem").reused);
  ASSERT_TRUE(ft.uniformity);
  EXPECT_EQ(to_json(*ft.uniformity), to_json(*r.uniformity));

  // Reused, not rerun: a study handed to run_comparison for the verified controllers is the one
  // that row carries, whatever it says; the other row runs its own.
  UniformityStudy given;
  given.radii = {42.0};
  given.verdict = UniformityVerdict::inconclusive;  // what this study says is not what run_comparison would find
  UniformityOptions uo;
  uo.max_exponent = 5;
  SimOptions sim = sim_options_from_problem(p);
  sim.record_trajectory = false;
  const Comparison c = run_comparison(p, p.compare.entries, sim, 2, nullptr, nullptr, &uo, &given);
  ASSERT_EQ(c.rows.size(), 2u);
  ASSERT_TRUE(c.rows[0].uniformity && c.rows[1].uniformity);
  EXPECT_EQ(c.rows[0].uniformity->verdict, UniformityVerdict::inconclusive);
  EXPECT_EQ(c.rows[0].uniformity->radii, std::vector<double>{42.0});
  EXPECT_EQ(c.rows[1].uniformity->verdict, UniformityVerdict::grows);
  // Without uniformity options no row gets a study.
  const Comparison none = run_comparison(p, p.compare.entries, sim, 2);
  for (const auto& row : none.rows) EXPECT_FALSE(row.uniformity);
}

TEST(ComparisonUniformity, ReportJsonCarriesEveryRowsStudyWithTheTopLevelFields) {
  const Problem p = fixed_time_vs_theorem();
  const VerificationResult r = verify_problem(p, quick());
  const nlohmann::json j = to_json(r);
  // The fields README.md documents for "uniformity".
  const std::set<std::string> fields{"radii",     "settling_time", "directions", "times",
                                     "verdict",   "law",           "stopped",    "fit_log",
                                     "fit_power", "lambda_min",    "predicted_slope_per_decade",
                                     "bound",     "settled_radius_max", "range_limited"};
  auto keys = [](const nlohmann::json& o) {
    std::set<std::string> k;
    for (const auto& [key, v] : o.items()) k.insert(key);
    return k;
  };
  ASSERT_TRUE(j["uniformity"].is_object());
  EXPECT_EQ(keys(j["uniformity"]), fields);
  const nlohmann::json& rows = j["comparison"]["rows"];
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) {
    ASSERT_TRUE(row["uniformity"].is_object()) << row.dump();
    EXPECT_EQ(keys(row["uniformity"]), fields);
    // The comparison's existing keys are still there.
    for (const char* k : {"label", "source", "controllers", "laws", "settling_time", "status", "ic", "cases",
                          "settled_fraction", "peak_u", "max_total_variation_rate", "max_integral_u2",
                          "disturbance_error_after_settling"})
      EXPECT_TRUE(row.contains(k)) << k;
  }
  EXPECT_EQ(rows[0]["uniformity"], j["uniformity"]);
  EXPECT_EQ(rows[0]["uniformity"]["verdict"], "uniform");
  EXPECT_EQ(rows[1]["label"], "theorem");
  EXPECT_EQ(rows[1]["uniformity"]["verdict"], "grows");
  EXPECT_EQ(rows[1]["uniformity"]["radii"], j["uniformity"]["radii"]);
  EXPECT_NEAR(rows[1]["uniformity"]["lambda_min"].get<double>(), LinearAsymptote{}.lambda_min(), 1e-9);
  // Bounded: the bound is the largest worst time, in the JSON as in the study.
  const auto worst = rows[0]["uniformity"]["settling_time"].get<std::vector<double>>();
  EXPECT_EQ(rows[0]["uniformity"]["bound"].get<double>(), *std::max_element(worst.begin(), worst.end()));

  // The terminal summary has a T(R) line per row.
  const std::string summary = format_summary(r);
  EXPECT_NE(summary.find("comparison T(R)"), std::string::npos) << summary;
  EXPECT_NE(summary.find("theorem"), std::string::npos);
  std::istringstream tail(summary.substr(summary.find("comparison T(R)")));
  std::map<std::string, std::string> verdict_of;  // the first word after the label
  for (std::string line; std::getline(tail, line);)
    for (const char* label : {"uchosma (problem)", "theorem"})
      if (line.rfind(std::string("    ") + label + " ", 0) == 0) {
        std::istringstream rest(line.substr(4 + std::string(label).size()));
        rest >> verdict_of[label];
      }
  EXPECT_EQ(verdict_of["uchosma (problem)"], "uniform") << summary;
  EXPECT_EQ(verdict_of["theorem"], "grows") << summary;

  // With the uniformity study off, no row has one and report.json says null.
  VerifyOptions off = quick();
  off.uniformity = false;
  const VerificationResult n = verify_problem(p, off);
  ASSERT_TRUE(n.comparison);
  for (const auto& row : n.comparison->rows) EXPECT_FALSE(row.uniformity);
  EXPECT_TRUE(to_json(n)["comparison"]["rows"][1]["uniformity"].is_null());
  EXPECT_EQ(format_summary(n).find("comparison T(R)"), std::string::npos);
}

TEST(ComparisonUniformity, AStopDuringARowsStudyInterruptsIt) {
  const Problem p = fixed_time_vs_theorem();
  std::atomic<bool> stop{false};
  VerifyOptions o = quick();
  o.stop = &stop;
  std::vector<std::string> stages;
  // The stop arrives when the theorem row's study begins (as a signal would).
  o.progress = [&](const std::string& stage, double) {
    if (stages.empty() || stages.back() != stage) stages.push_back(stage);
    if (stage == "comparison: T(R) of theorem") stop.store(true);
  };
  const VerificationResult r = verify_problem(p, o);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.verdict, Verdict::inconclusive);
  ASSERT_TRUE(r.comparison);
  const ComparisonRow& th = row_of(*r.comparison, "theorem");
  ASSERT_TRUE(th.uniformity);
  EXPECT_EQ(th.uniformity->stopped, "interrupted");
  EXPECT_TRUE(th.uniformity->radii.empty());
  EXPECT_NE(th.uniformity->verdict, UniformityVerdict::grows);
  // The verified row's study (reused, done before the stop) is whole.
  ASSERT_TRUE(r.comparison->rows[0].uniformity);
  EXPECT_EQ(r.comparison->rows[0].uniformity->verdict, UniformityVerdict::uniform);
  EXPECT_NE(std::find(stages.begin(), stages.end(), "comparison: T(R) of theorem"), stages.end());
  EXPECT_EQ(std::find(stages.begin(), stages.end(), "comparison: T(R) of uchosma (problem)"), stages.end());
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(ComparisonUniformity, TheReportDrawsEveryRowsTRInOneFigureAndTabulatesTheVerdicts) {
  const Problem p = fixed_time_vs_theorem();
  const VerificationResult r = verify_problem(p, quick());
  const auto dir = fixture::report_dir("comparison-uniformity");
  write_report(p, r, dir);
  // uniformity.dat: one line per radius; R, worst, marker, one column per direction, then the
  // theorem row's worst and marker (the verified row is the black "worst" column itself).
  std::istringstream in(slurp(dir / "uniformity.dat"));
  std::string line, header;
  std::size_t lines = 0;
  const std::size_t columns = 3 + r.uniformity->directions.size() + 2;
  std::vector<double> theorem;
  while (std::getline(in, line)) {
    if (line.rfind("# R ", 0) == 0) header = line;
    if (line.empty() || line[0] == '#') continue;
    ++lines;
    std::istringstream ls(line);
    std::vector<std::string> cells{std::istream_iterator<std::string>(ls), std::istream_iterator<std::string>()};
    ASSERT_EQ(cells.size(), columns) << line;
    theorem.push_back(std::stod(cells[columns - 2]));
  }
  EXPECT_NE(header.find("theorem_worst"), std::string::npos) << header;
  EXPECT_EQ(lines, 8u);
  const std::vector<double>& expected = row_of(*r.comparison, "theorem").uniformity->worst;
  ASSERT_EQ(theorem.size(), expected.size());
  for (std::size_t i = 0; i < theorem.size(); ++i) EXPECT_NEAR(theorem[i], expected[i], 1e-9 * expected[i]);  // %.10g
  const std::string svg = slurp(dir / "uniformity.svg");
  EXPECT_NE(svg.find("theorem (grows)"), std::string::npos);
  EXPECT_NE(svg.find("uchosma (problem) (uniform)"), std::string::npos);
  // The comparison table has a T(R) column with each row's verdict.
  const std::string md = slurp(dir / "report.md");
  const std::string comparison = md.substr(md.find("## Comparison"));
  EXPECT_NE(comparison.find("T(R)"), std::string::npos);
  EXPECT_NE(comparison.find("uniform: T(R) ≤"), std::string::npos) << comparison;
  EXPECT_NE(comparison.find("grows: T(R) from"), std::string::npos) << comparison;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace uchosma::verifier
