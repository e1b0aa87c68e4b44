// The paper's examples (problems/paper/) at reduced size: each file is loaded and its
// settings overridden (fewer initial conditions, shorter horizon, larger step), and the paper's
// qualitative claims are asserted where they hold. Where they do not, a test named
// ..._NotReproduced_... asserts the observed contrary fact (docs/paper-reproduction.md explains
// each one with the full-size numbers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "uchosma/problem/comparison.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma_verify/comparison.hpp"
#include "uchosma_verify/conditions_check.hpp"
#include "verify/comparison_rows.hpp"

namespace uchosma::verifier {
namespace {

/// A paper problem at reduced size: `ics` replaces the scenario's (no grid), shorter horizon,
/// and optionally a larger step. Settling to ε = 1e-3 needs the file's step 1e-4 on these loops
/// (at 1e-3 the sliding-mode ripple is about ε: the arm's tracking "settles" at 17.3 s instead of
/// 9.47 s and the car not at all), so the tests that time settling keep it.
Problem reduced(const std::string& file, double horizon, double step, std::vector<std::vector<double>> ics) {
  Problem p = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/paper/" + file);
  p.scenario.horizon = horizon;
  p.scenario.ic_box.clear();
  p.scenario.grid.clear();
  if (!ics.empty()) p.scenario.ics = std::move(ics);
  p.simulation.step = step;
  return p;
}

Problem with_row(const Problem& p, const std::string& name) {
  std::string why;
  auto row = resolve_comparison_name(p, name, &why);
  EXPECT_TRUE(row.has_value()) << why;
  Problem q = p;
  if (row) q.controllers = row->controllers;
  return q;
}

SimResult run(const Problem& p, const std::vector<double>& ic, bool record = false) {
  SimOptions o = sim_options_from_problem(p);
  o.record_trajectory = record;
  o.output_rate = 0.0;  // every step
  return simulate(make_closed_loop(p), ic, o);
}

/// Total variation of u per second over [t0, T_end] of a recorded trajectory.
double tail_variation_rate(const Trajectory& tr, double t0) {
  double tv = 0.0, t_first = -1.0;
  for (std::size_t k = 1; k < tr.t.size(); ++k) {
    if (tr.t[k - 1] < t0) continue;
    if (t_first < 0) t_first = tr.t[k - 1];
    for (std::size_t j = 0; j < tr.u[k].size(); ++j) tv += std::abs(tr.u[k][j] - tr.u[k - 1][j]);
  }
  return tv / (tr.t.back() - t_first);
}

using fixture::row_of;

// ---- Sec. 4.1: robot arm --------------------------------------------------------------------------

TEST(Paper41, TwistingControlSwitchesWhileUchosmaControlIsContinuous) {
  // Fig. 3: "HODSMC is discontinuous in nature while the CTSMC and proposed are continuous".
  const Problem p = reduced("arm_stabilisation.toml", 12.0, 1e-3, {});
  const SimResult uch = run(p, {10.0, 0.0}, true);
  const SimResult tw = run(with_row(p, "twisting"), {10.0, 0.0}, true);
  const double rate_uch = tail_variation_rate(*uch.trajectory, 8.0);
  const double rate_tw = tail_variation_rate(*tw.trajectory, 8.0);
  EXPECT_EQ(uch.status, SimStatus::settled);
  EXPECT_GT(rate_tw, 100.0 * rate_uch) << "TV/s over [8, 12] s: twisting " << rate_tw << ", UCHOSMA " << rate_uch;
  EXPECT_FALSE(make_closed_loop(with_row(p, "twisting")).controllers[0]->is_continuous());
  EXPECT_TRUE(make_closed_loop(p).controllers[0]->is_continuous());
}

TEST(Paper41, UchosmaDisturbanceEstimateTracksTheAppliedDisturbance) {
  // Fig. 6: −v tracks d once σ = 0. d = 2 + 4 sin(t/2) + 0.6 sin(10t) swings over [-2.6, 6.6];
  // after settling −v stays within 0.23 of it (0.220 at full size, 9.47 s to settle).
  const Problem p = reduced("arm_tracking.toml", 12.0, 1e-4, {});
  const SimResult r = run(p, {-100.0, -30.0}, true);
  ASSERT_EQ(r.status, SimStatus::settled);
  EXPECT_LT(r.disturbance_error_after_settling, 0.23);
  // ... and it does not track before σ reaches 0: the error at t = 0 is |0 − d(0)| = 2.
  const Trajectory& tr = *r.trajectory;
  EXPECT_NEAR(std::abs(tr.disturbance_estimate[0][0] - tr.disturbance[0][0]), 2.0, 1e-9);
}

TEST(Paper41, Phi2AsPrintedSettlesButItsEstimateDoesNotTrackTheDisturbance) {
  // docs/theory.md §9.1: with the printed φ2 (2μ1μ2|σ| instead of 2μ1μ2σ) the v-equation has an
  // equilibrium at σ* < 0 (2μ1μ2|σ| = ½μ1² + (3/2)μ2²σ², stable at σ* = −μ1/μ2), so from a start with σ(0) = x2(0) > 0
  // σ stays away from 0 and −v is off d by about 14.7 after the states have settled; the
  // corrected φ2 keeps it within 0.23.
  const Problem p = reduced("arm_tracking.toml", 12.0, 1e-4, {});
  Problem printed = p;
  printed.controllers[0].phi2 = "as_printed";
  const std::vector<double> ic{0.0, 15.0};
  const SimResult good = run(p, ic);
  const SimResult bad = run(printed, ic);
  ASSERT_EQ(good.status, SimStatus::settled);
  ASSERT_EQ(bad.status, SimStatus::settled);
  EXPECT_LT(good.disturbance_error_after_settling, 0.23);
  EXPECT_GT(bad.disturbance_error_after_settling, 10.0);
  EXPECT_GT(bad.sup_sigma_after_settling, 0.3);  // 0.49 here
  EXPECT_LT(good.sup_sigma_after_settling, 0.01);
  // From a start with x2(0) < 0 the two forms agree within 0.01: the typo matters once σ > 0.
  const SimResult good_neg = run(p, {0.0, -15.0}), bad_neg = run(printed, {0.0, -15.0});
  EXPECT_NEAR(bad_neg.disturbance_error_after_settling, good_neg.disturbance_error_after_settling, 0.01);
}

TEST(Paper41, NotReproduced_SettlingTimeGrowsWithTheInitialCondition) {
  // "states are converging to zero uniformly irrespective of different initial conditions":
  // the settling time from (−100, −30) is more than twice that from (1, 1) (docs/theory.md §8).
  const Problem p = reduced("arm_stabilisation.toml", 12.0, 1e-4, {});
  const SimResult small = run(p, {1.0, 1.0});
  const SimResult large = run(p, {-100.0, -30.0});
  ASSERT_EQ(small.status, SimStatus::settled);
  ASSERT_EQ(large.status, SimStatus::settled);
  EXPECT_GT(*large.settling_time, 2.0 * *small.settling_time);
}

TEST(Paper41, NotReproduced_HodsmcWithThePapersGainsDoesNotSettleUnderTheDisturbance) {
  // Twisting needs K2 > sup|d| (= 6.6 here) but Sec. 4.1 uses K2 = 5: it does not settle.
  const Problem p = with_row(reduced("arm_stabilisation.toml", 12.0, 1e-3, {}), "twisting");
  for (const auto& ic : std::vector<std::vector<double>>{{10.0, 0.0}, {-100.0, -30.0}})
    EXPECT_EQ(run(p, ic).status, SimStatus::not_settled);
}

TEST(Paper41, NotReproduced_CtsmcSettlesFasterThanUchosma) {
  // "In case of CTSMC ... states take a longer time to converge ... as compared to the proposed
  // controller": with the printed gains CTSMC settles first from each of these starts.
  const Problem p = reduced("arm_stabilisation.toml", 12.0, 1e-4, {});
  const Problem c = with_row(p, "ctsmc");
  for (const auto& ic : std::vector<std::vector<double>>{{10.0, 0.0}, {-100.0, -30.0}, {1.0, 1.0}}) {
    const SimResult u = run(p, ic), k = run(c, ic);
    ASSERT_EQ(u.status, SimStatus::settled);
    ASSERT_EQ(k.status, SimStatus::settled);
    EXPECT_LT(*k.settling_time, *u.settling_time) << "ic " << ic[0] << ", " << ic[1];
  }
}

TEST(Paper41, NotReproduced_ExampleGainsViolateTheorem1) {
  const ConditionsCheck c = check_conditions(load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/paper/arm_stabilisation.toml"));
  ASSERT_TRUE(c.loops.at(0).report.has_value());
  std::vector<std::string> failed;
  for (const auto& x : c.loops[0].report->conditions)
    if (!x.holds) failed.push_back(x.id);
  EXPECT_NE(std::find(failed.begin(), failed.end(), "sta_gain_1"), failed.end());
  EXPECT_NE(std::find(failed.begin(), failed.end(), "sta_gain_2"), failed.end());
}

// ---- comparison rows ----------------------------------------------------------------------------

TEST(Comparison, RowsOfThePaperProblem) {
  const Problem p = reduced("arm_stabilisation.toml", 12.0, 1e-3, {{10.0, 0.0}, {1.0, 1.0}});
  SimOptions o = sim_options_from_problem(p);
  const Comparison c = run_comparison(p, p.compare.entries, o, 0);
  ASSERT_EQ(c.rows.size(), 5u);
  EXPECT_EQ(c.rows[0].label, "uchosma (problem)");
  EXPECT_EQ(c.rows[0].source, "problem");
  EXPECT_EQ(c.rows[1].label, "twisting");  // `kinds` order
  EXPECT_EQ(c.rows[2].label, "ctsmc");
  EXPECT_EQ(c.figure_ic, (std::vector<double>{10.0, 0.0}));
  const ComparisonRow& u = c.rows[0];
  const ComparisonRow& tw = row_of(c, "twisting");
  EXPECT_EQ(u.cases, 2);
  EXPECT_DOUBLE_EQ(u.settled_fraction, 1.0);
  EXPECT_TRUE(u.continuous);
  EXPECT_TRUE(u.has_estimate);
  ASSERT_TRUE(u.disturbance_error.has_value());
  EXPECT_FALSE(tw.continuous);
  EXPECT_FALSE(tw.has_estimate);
  EXPECT_FALSE(tw.disturbance_error.has_value());
  EXPECT_GT(tw.max_total_variation_rate, 10.0 * u.max_total_variation_rate);
  // Twisting's worst case is unsettled: its worst IC is one of the two, its settled fraction < 1.
  EXPECT_NE(tw.worst.status, SimStatus::settled);
  EXPECT_LT(tw.settled_fraction, 1.0);
  for (const auto& r : c.rows) {
    EXPECT_TRUE(r.error.empty()) << r.label << ": " << r.error;
    EXPECT_FALSE(r.trajectory.t.empty()) << r.label;
    EXPECT_GT(r.peak_u, 0.0) << r.label;
  }
  // The same row simulated alone gives the same numbers.
  const SimResult alone = run(p, {10.0, 0.0});
  EXPECT_DOUBLE_EQ(u.peak_u, std::max(alone.peak_u, run(p, {1.0, 1.0}).peak_u));
}

TEST(Comparison, TunedRowAndRegistryExamples) {
  Problem p = reduced("arm_stabilisation.toml", 6.0, 1e-3, {{1.0, 1.0}});
  p.controllers[0].params["k"] = {6.0, 7.0};  // what --gains does
  const auto rows = resolve_comparison(p, {"linear"});
  const Comparison c = run_comparison(p, rows, sim_options_from_problem(p), 1);
  ASSERT_EQ(c.rows.size(), 3u);
  EXPECT_EQ(c.rows[0].label, "uchosma (problem)");
  EXPECT_EQ(c.rows[0].controllers[0].params.at("k"), (std::vector<double>{5.0, 6.0}));
  EXPECT_EQ(c.rows[1].label, "uchosma (tuned)");
  EXPECT_EQ(c.rows[1].source, "tuned");
  EXPECT_EQ(c.rows[1].controllers[0].params.at("k"), (std::vector<double>{6.0, 7.0}));
  EXPECT_EQ(c.rows[2].source, "registry example");
  EXPECT_NE(c.rows[0].peak_u, c.rows[1].peak_u);
  // JSON: one object per row, the example row says so.
  const nlohmann::json j = to_json(c);
  ASSERT_EQ(j["rows"].size(), 3u);
  EXPECT_EQ(j["rows"][2]["source"], "registry example");
  EXPECT_TRUE(j["rows"][2]["disturbance_error_after_settling"].is_null());
  EXPECT_NE(format_comparison(c).find("registry example gains"), std::string::npos);
}

// ---- Sec. 4.2: car --------------------------------------------------------------------------------

TEST(Paper42, CarReachesThePathFromThePapersStartAndUchosmaBeatsHostc) {
  // Figs. 8-11: tracking deviations converge under d = 2 + 0.2 sin t; "least settling time for
  // the proposed one" against HOSTC (with the registry's HOSTC gains: the paper prints none).
  const Problem p = reduced("car_tracking.toml", 22.0, 1e-4, {});
  const std::vector<double> start{-5.0, -5.0, 0.0};
  const SimResult u = run(p, start, true);
  const SimResult h = run(with_row(p, "hostc"), start);
  ASSERT_EQ(u.status, SimStatus::settled);
  if (h.status == SimStatus::settled) {
    EXPECT_LT(*u.settling_time, *h.settling_time);
  }
  // At the end the car is on y = 10 sin(0.05 x) + 5 (physical state x1 = x, x2 = y).
  const auto& x = u.trajectory->x.back();
  EXPECT_NEAR(x[1], 10.0 * std::sin(0.05 * x[0]) + 5.0, 1e-2);
  EXPECT_GT(x[0], 150.0);  // it drove forward at 10 m/s
}

TEST(Paper42, HodsmcControlSwitchesWhileUchosmaControlIsContinuous) {
  // Figs. 12-13: "the control is continuous in Fig. 12" (UCHOSMA), "Fig. 13 shows the
  // discontinuous nature of the control input for HODSMC". HODSMC of order 3 is Levant's nested
  // 3-sliding controller (row "hodsmc", kind nested_hosm, alpha = 10). Over [2, 8] s from the
  // paper's start its steering rate switches every few steps (TV/s about 7.8e3 at full size)
  // while UCHOSMA's varies slowly (about 0.05 per s): far more than 1000x. The comparison rows
  // say the same over the grid (2104 vs 0.326 per s at full size).
  const Problem p = reduced("car_tracking.toml", 8.0, 1e-4, {{-5.0, -5.0, 0.0}});
  const std::vector<double> start{-5.0, -5.0, 0.0};
  const SimResult u = run(p, start, true);
  const SimResult h = run(with_row(p, "hodsmc"), start, true);
  const double rate_u = tail_variation_rate(*u.trajectory, 2.0);
  const double rate_h = tail_variation_rate(*h.trajectory, 2.0);
  EXPECT_GT(rate_h, 1000.0 * rate_u) << "TV/s over [2, 8] s: HODSMC " << rate_h << ", UCHOSMA " << rate_u;
  EXPECT_GT(rate_h, 1000.0);
  EXPECT_FALSE(make_closed_loop(with_row(p, "hodsmc")).controllers[0]->is_continuous());
  EXPECT_TRUE(make_closed_loop(p).controllers[0]->is_continuous());
  // The HODSMC row is not the twisting law: twisting is second order only.
  std::string why;
  EXPECT_FALSE(resolve_comparison_name(p, "twisting", &why).has_value());
  EXPECT_NE(why.find("order 3"), std::string::npos) << why;

  const auto rows = resolve_comparison(p, {"hodsmc"});
  const Comparison c = run_comparison(p, rows, sim_options_from_problem(p), 1);
  ASSERT_EQ(c.rows.size(), 2u);
  const ComparisonRow& ru = c.rows[0];
  const ComparisonRow& rh = row_of(c, "hodsmc");
  EXPECT_TRUE(rh.error.empty()) << rh.error;
  EXPECT_EQ(rh.source, "table");
  EXPECT_FALSE(rh.continuous);
  EXPECT_TRUE(ru.continuous);
  EXPECT_GT(rh.max_total_variation_rate, 1000.0 * ru.max_total_variation_rate);
}

TEST(Paper42, NotReproduced_HodsmcReachesALooseBallFirstButNeverTheEpsilonBall) {
  // "least settling time for the proposed one" against HODSMC holds only in the toolkit's strict
  // sense. HODSMC reaches the 3-sliding set: after 10 s |e1| < 1e-5 (1.6e-6 at full size), but
  // e3 chatters at about 0.027 (the discretisation of the sign law, O(h)), so it never enters
  // the ball ε = 1e-3 of all three chain coordinates. Into the ball ε = 0.05 it is first (6.52 s
  // against UCHOSMA's 12.77 s from the paper's start at full size).
  Problem p = reduced("car_tracking.toml", 14.0, 1e-4, {});
  const std::vector<double> start{-5.0, -5.0, 0.0};
  const SimResult strict = run(with_row(p, "hodsmc"), start, true);
  EXPECT_EQ(strict.status, SimStatus::not_settled);
  double e1 = 0.0, e3 = 0.0;
  const Trajectory& tr = *strict.trajectory;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    if (tr.t[k] < 10.0) continue;
    e1 = std::max(e1, std::abs(tr.e[k][0]));
    e3 = std::max(e3, std::abs(tr.e[k][2]));
  }
  EXPECT_LT(e1, 1e-5);
  EXPECT_GT(e3, 1e-3);
  EXPECT_LT(e3, 0.05);
  p.scenario.eps = 0.05;
  const SimResult h = run(with_row(p, "hodsmc"), start), u = run(p, start);
  ASSERT_EQ(h.status, SimStatus::settled);
  ASSERT_EQ(u.status, SimStatus::settled);
  EXPECT_LT(*h.settling_time, *u.settling_time);
}

// ---- Sec. 4.4: helicopter ---------------------------------------------------------------------------

TEST(Paper44, HelicopterStabilisesAndTracksSetPointsFromEveryStart) {
  // Figs. 16-19: states converge from several ICs; pitch and yaw reach their set-points.
  for (const char* file : {"helicopter_stabilisation.toml", "helicopter_setpoint.toml"}) {
    const Problem p = reduced(file, 4.0, 1e-4, {});
    for (const auto& ic : p.scenario.ics) {
      const SimResult r = run(p, ic);
      EXPECT_EQ(r.status, SimStatus::settled) << file;
      EXPECT_LT(r.settling_time.value_or(99.0), 2.0) << file;
    }
  }
}

TEST(Paper44, RigSamplingMultipliesChatteringButNotSettlingTime) {
  // Sec. 4.4.3 on the rig model (4 kHz ZOH, encoders, ±24/±15 V) against the ideal implicit loop
  // with the same gains: the settling time (ε = 1e-2) is the same within 0.1 s, the total
  // variation of the voltages is hundreds of times larger (the sign in φ2 switches every sample),
  // and the voltages never reach the limits (peak about 1 V).
  Problem rig = reduced("helicopter_rig.toml", 16.0, 1e-4, {{-0.2, 0.0, -0.5, 0.0}});
  Problem ideal = rig;
  ideal.simulation.method = SimulationMethod::implicit;
  ideal.simulation.encoder_counts.clear();
  ideal.simulation.u_limit.clear();
  ideal.simulation.step = 2.5e-4;
  const SimResult a = run(rig, rig.scenario.ics[0]);
  const SimResult b = run(ideal, rig.scenario.ics[0]);
  ASSERT_EQ(a.status, SimStatus::settled);
  ASSERT_EQ(b.status, SimStatus::settled);
  EXPECT_NEAR(*a.settling_time, *b.settling_time, 0.1);
  EXPECT_GT(a.total_variation, 100.0 * b.total_variation);
  EXPECT_LT(a.peak_u, 15.0);
}

}  // namespace
}  // namespace uchosma::verifier
