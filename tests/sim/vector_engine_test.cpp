// The vector engine (lib/src/sim/vector/: SIMD across the trajectories of a block, for `euler`
// and `implicit` on the robot arm, the car, the helicopter and chain plants from compiled
// expressions, the same model and law templates as the scalar engine) against the scalar engine
// (SimOptions::vector_lanes = false), which is the reference. Every test runs both methods;
// `sampled` (RK4 between the samples) has its own section at the end.
//
// The two perform the same floating-point operations in the same order except cos/sin/tan, ∛
// and pow, where the vector versions (sim/vector/lane_math.hpp) differ from glibc's by a few
// ulps (~1e-15 relative) per call. What that does to a run, and so the tolerances below:
//  - Before the loop reaches its sliding regime the closed loop is smooth and contracting, so
//    the per-step differences of ~1e-15 stay small: peak |u| (reached in the first steps), ∫u²,
//    ITAE agree to 1e-8 relative (observed ≤ 5e-11) and the recorded states to 1e-9 relative
//    until σ first changes sign.
//  - The settling time is a grid time at which max|e| crosses ε on the smooth approach: it
//    agrees within one step (observed: equal on every case here).
//  - In the sliding regime φ2 contains sign(σ) (paper eq. 12), a jump of λ2 μ1²: once the two
//    runs differ by an ulp their discrete chattering switches at different steps. Quantities
//    made of the chattering — total variation of u, sup|σ| and the estimate error after
//    settling, the states once sliding — agree only to the size of the chattering band: TV to
//    1e-3 relative (observed ≤ 3e-4), the sups after settling to 1e-4 relative (observed
//    ≤ 6e-7), the states to 1e-5 relative, a hundredth of ε = 1e-3 (observed ≤ 3e-7).
// The comparison laws (controllers/comparison_laws.hpp) have tolerances of their own, stated and
// explained with their observed values at comparison_tolerance below.
// Statuses (diverged, work_limit, non-finite values) and steps are the same exactly; no timing
// is asserted anywhere. Under the sanitizers the long studies run shorter horizons from fewer
// starts (tests/sanitized_build.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "shipped_problems.hpp"
#include "sanitized_build.hpp"
#include "sim/simd_cpu.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

namespace uchosma {
namespace {

using testing::shipped;

using testing::shipped_with_d;

// A shipped UCHOSMA problem under variant fixed_time (docs/theory.md §13): its gains plus the
// high-degree part −Σ k∞_i ⌈x_i⌋^{β_i}, without delta0 (the variant has none).
Problem shipped_fixed_time(const std::string& name, const std::string& k_inf, const std::string& beta) {
  std::ifstream in(std::string(UCHOSMA_PROBLEMS_DIR) + "/" + name + ".toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string edited = std::regex_replace(text.str(), std::regex("\ndelta0 = [0-9.]+"), "");
  edited = std::regex_replace(edited, std::regex("\nvariant = \"theorem\""),
                              "\nvariant = \"fixed_time\"\nk_inf = " + k_inf + "\nbeta = " + beta);
  return parse_problem(edited, name + "_fixed_time.toml");
}

constexpr SimulationMethod kMethods[] = {SimulationMethod::euler, SimulationMethod::implicit};

std::string method_name(SimulationMethod m) {
  return m == SimulationMethod::euler ? "euler" : "implicit";
}

SimOptions options(const Problem& p, SimulationMethod method, double step, double horizon) {
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = method;
  o.settings.step = step;
  o.horizon = horizon;
  return o;
}

SimOptions scalar(SimOptions o) {
  o.vector_lanes = false;
  return o;
}

// A machine whose CPU cannot run the kernels this build has skips (visibly); on one that can, every
// run below must come from the engine it is compared as (SimResult::engine), so a fallback to
// the scalar engine fails instead of comparing scalar with scalar.
class VectorEngine : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!testing::cpu_runs_simd()) GTEST_SKIP() << "this build or CPU has no vector engine";
  }
};

// The vector engine's run and the scalar engine's from the same options, each checked to come from
// its engine.
std::pair<SimResult, SimResult> both(const ClosedLoop& loop, const std::vector<double>& ic, const SimOptions& o) {
  SimResult a = simulate(loop, ic, o), b = simulate(loop, ic, scalar(o));
  EXPECT_EQ(a.engine, SimEngine::vector_lanes);
  EXPECT_EQ(b.engine, SimEngine::scalar_fixed_step);
  return {std::move(a), std::move(b)};
}

std::vector<std::vector<double>> ics_of(const Problem& p, int n) {
  std::vector<std::vector<double>> out = p.scenario.ics;
  const auto& box = p.scenario.ic_box;
  std::vector<double> corner;
  for (const auto& b : box) corner.push_back(b.first);
  out.push_back(corner);
  for (int i = 0; i < n; ++i) {
    std::vector<double> ic;
    for (std::size_t d = 0; d < box.size(); ++d) {
      const double f = std::fmod(0.37 * (i + 1) * (d + 1.3), 1.0);
      ic.push_back(box[d].first + (box[d].second - box[d].first) * f);
    }
    out.push_back(ic);
  }
  return out;
}

void expect_rel(double a, double b, double tol, const std::string& what) {
  EXPECT_LE(std::abs(a - b), tol * std::max(std::abs(a), std::abs(b))) << what << ": " << a
                                                                        << " vs " << b;
}

// What every engine comparison below checks, with the tolerances of the file comment: the same
// status and steps, the settling time within one step h, peak |u| to 1e-8 relative, ∫u² and ITAE
// to `smooth_tol`, the total variation to `tv_tol` (1e-3). Call under ASSERT_NO_FATAL_FAILURE.
void expect_engines_agree(const SimResult& a, const SimResult& b, double h, double smooth_tol,
                          const std::string& what, double tv_tol = 1e-3) {
  ASSERT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.steps, b.steps) << what;
  ASSERT_EQ(a.settling_time.has_value(), b.settling_time.has_value()) << what;
  if (a.settling_time) {
    EXPECT_LE(std::abs(*a.settling_time - *b.settling_time), 1.0001 * h) << what;
  }
  expect_rel(a.peak_u, b.peak_u, 1e-8, what + " peak_u");
  expect_rel(a.integral_u2, b.integral_u2, smooth_tol, what + " integral_u2");
  expect_rel(a.itae, b.itae, smooth_tol, what + " itae");
  expect_rel(a.total_variation, b.total_variation, tv_tol, what + " total_variation");
}

TEST_F(VectorEngine, RunsTheShippedArmCarAndHelicopterOnEveryMethodButCvode) {
  for (const std::string name : {"robot_arm", "car", "helicopter"}) {
    const Problem p = shipped(name);
    const ClosedLoop loop = make_closed_loop(p);
    for (SimulationMethod m : kMethods) {
      SimOptions o = options(p, m, 1e-3, 1.0);
      ASSERT_TRUE(runs_on_vector_engine(loop, o)) << name << " " << method_name(m);
      EXPECT_FALSE(runs_on_vector_engine(loop, scalar(o))) << name;
      o.measured_loops = {0};
      EXPECT_TRUE(runs_on_vector_engine(loop, o)) << name << " measuring loop 0";
    }
    // `sampled` with RK4 between the samples runs on the lanes; CVODE and a state-dependent d
    // (needed at every RK4 stage's state) stay on the scalar engine.
    SimOptions o = options(p, SimulationMethod::sampled, 1e-3, 1.0);
    EXPECT_TRUE(runs_on_vector_engine(loop, o)) << name;
    EXPECT_FALSE(runs_on_vector_engine(loop, scalar(o))) << name;
    o.settings.plant_integrator = PlantIntegrator::cvode;
    EXPECT_FALSE(runs_on_vector_engine(loop, o)) << name << " cvode";
  }
  const Problem q = shipped_with_d("robot_arm", "2 + 0.01*x2");
  EXPECT_FALSE(runs_on_vector_engine(make_closed_loop(q), options(q, SimulationMethod::sampled, 1e-3, 1.0)));
  EXPECT_TRUE(runs_on_vector_engine(make_closed_loop(q), options(q, SimulationMethod::euler, 1e-3, 1.0)));
}

TEST_F(VectorEngine, AgreesWithTheScalarEngineWithinTheStatedTolerances) {
  struct Case {
    std::string name;
    std::vector<int> measured;  ///< SimOptions::measured_loops (empty: all)
  };
  for (const Case& cs : {Case{"robot_arm", {}}, Case{"car", {}}, Case{"helicopter", {}},
                         Case{"helicopter", {0}}})
  for (SimulationMethod m : kMethods) {
    const std::string name = cs.name + (cs.measured.empty() ? "" : " (pitch measured)");
    const Problem p = shipped(cs.name);
    const ClosedLoop loop = make_closed_loop(p);
    const double h = 1e-4;
    SimOptions o = options(p, m, h, testing::full_or_light(20.0, 3.0));
    o.measured_loops = cs.measured;
    o.record_trajectory = true;
    o.output_rate = 50.0;
    for (const auto& ic : ics_of(p, testing::full_or_light(6, 1))) {
      const std::string what = name + " " + method_name(m) + " ic " + ::testing::PrintToString(ic);
      const auto [a, b] = both(loop, ic, o);
      // The helicopter's starts are small (|x| < 1): under explicit Euler both loops reach their
      // chattering sliding regime within the first second, so ∫u² and ITAE carry the chattering
      // band (observed ≤ 1.4e-8 relative): 1e-6 there, 1e-8 elsewhere.
      const double smooth_tol = cs.name == "helicopter" && m == SimulationMethod::euler ? 1e-6 : 1e-8;
      ASSERT_NO_FATAL_FAILURE(expect_engines_agree(a, b, h, smooth_tol, what));
      expect_rel(a.sup_sigma_after_settling, b.sup_sigma_after_settling, 1e-4, what + " sup_sigma");
      expect_rel(a.disturbance_error_after_settling, b.disturbance_error_after_settling, 1e-4,
                 what + " disturbance_error");
      ASSERT_TRUE(a.trajectory && b.trajectory) << what;
      const Trajectory &ta = *a.trajectory, &tb = *b.trajectory;
      ASSERT_EQ(ta.t.size(), tb.t.size()) << what;
      // Until the first entry into the ε-ball: 1e-9 relative; after it: the chattering band.
      // Until σ first changes sign (the first switching of sign(σ) in φ2): 1e-9 relative;
      // after it: 1e-5 relative, a hundredth of ε, the scale at which settling is decided
      // (observed ≤ 3e-7 on the arm, ≤ 1e-14 on the car).
      bool sliding = false;
      for (std::size_t j = 0; j < ta.t.size(); ++j) {
        ASSERT_EQ(ta.t[j], tb.t[j]) << what;
        for (std::size_t l = 0; l < tb.sigma[j].size(); ++l)  // any loop's σ
          sliding = sliding || (j > 0 && (tb.sigma[j][l] == 0.0 ||
                                          (tb.sigma[j][l] > 0.0) != (tb.sigma[j - 1][l] > 0.0)));
        for (std::size_t i = 0; i < ta.x[j].size(); ++i) {
          const double tol = (sliding ? 1e-5 : 1e-9) * (1.0 + std::abs(tb.x[j][i]));
          EXPECT_LE(std::abs(ta.x[j][i] - tb.x[j][i]), tol)
              << what << " x" << i + 1 << " at t = " << ta.t[j];
        }
      }
    }
  }
}

// Bhat–Bernstein's law (UCHOSMA's u0 alone, NominalLoopModel) on the arm and on both helicopter
// loops: on the vector engine for both methods (`implicit` is explicit Euler without a
// super-twisting part, as on the scalar engine), within the smooth-regime tolerances (no sign(σ)
// term: the law is continuous, so nothing chatters).
TEST_F(VectorEngine, BhatBernsteinRunsOnLanesAsOnTheScalarEngine) {
  for (const std::string name : {"robot_arm", "helicopter"}) {
    Problem p = shipped(name);
    for (ControllerSpec& c : p.controllers) c = {"bhat_bernstein", "", "", {{"alpha", {0.5}}, {"k", {30.0, 12.0}}}};
    const ClosedLoop loop = make_closed_loop(p);
    for (SimulationMethod m : kMethods) {
      const SimOptions o = options(p, m, 1e-4, testing::full_or_light(10.0, 2.0));
      ASSERT_TRUE(runs_on_vector_engine(loop, o)) << name;
      SimOptions oe = o;
      oe.settings.method = SimulationMethod::euler;
      for (const auto& ic : ics_of(p, testing::full_or_light(3, 1))) {
        const std::string what = name + " " + method_name(m) + " ic " + ::testing::PrintToString(ic);
        const auto [a, b] = both(loop, ic, o);
        ASSERT_EQ(a.status, b.status) << what;
        EXPECT_EQ(a.steps, b.steps) << what;
        if (a.settling_time && b.settling_time) {
          EXPECT_LE(std::abs(*a.settling_time - *b.settling_time), 1.0001e-4) << what;
        }
        expect_rel(a.peak_u, b.peak_u, 1e-8, what + " peak_u");
        expect_rel(a.integral_u2, b.integral_u2, 1e-8, what + " integral_u2");
        expect_rel(a.itae, b.itae, 1e-8, what + " itae");
        EXPECT_EQ(a.itae, simulate(loop, ic, oe).itae) << what << ": implicit is Euler here";
      }
    }
  }
}

// Variant fixed_time runs on the vector engine with no code of its own (nominal_law<T> with the
// high-degree part, uchosma_law.hpp): the arm with β = 4/3 (β_i = (2, 4/3): the integer and
// four_thirds kernels), the car with β = 5/4 (β_i = (5/2, 5/3, 5/4): pow, five_thirds, pow),
// from the shipped box, and for the arm also from ten times its corner, where the high-degree
// part dominates (on the car it already does inside the box, 0.2·10^(5/2) = 63 against the
// linear 10 in e1; beyond the box the car's own runs, theorem variant included, pass near its
// singular actuator map and the two engines part by more than the chattering band).
// Tolerances as above.
TEST_F(VectorEngine, RunsTheFixedTimeVariantAsTheScalarEngineDoes) {
  struct FixedTimeCase {
    Problem p;
    std::vector<double> far;
  };
  const FixedTimeCase cases[] = {
      {shipped_fixed_time("robot_arm", "[0.5, 0.25]", "1.3333333333333333"), {1000.0, 300.0}},
      {shipped_fixed_time("car", "[0.2, 1.0, 1.5]", "1.25"), {}}};
  const double h = 1e-4;
  for (const auto& [p, far] : cases)
  for (SimulationMethod m : kMethods) {
    ASSERT_EQ(p.controllers.at(0).variant, "fixed_time");
    const ClosedLoop loop = make_closed_loop(p);
    const SimOptions o = options(p, m, h, testing::full_or_light(6.0, 2.0));
    ASSERT_TRUE(runs_on_vector_engine(loop, o)) << p.name << " " << method_name(m);
    std::vector<std::vector<double>> ics = ics_of(p, testing::full_or_light(3, 1));
    if (!far.empty()) ics.push_back(far);
    for (const auto& ic : ics) {
      const std::string what = p.name + " " + method_name(m) + " ic " + ::testing::PrintToString(ic);
      const auto [a, b] = both(loop, ic, o);
      ASSERT_NO_FATAL_FAILURE(expect_engines_agree(a, b, h, 1e-8, what));
    }
  }
}

// The first control of a fixed-time run, on both engines, against a hand computation: robot arm
// (J = 3.5, g l / J = 2.8, r = sin² t so r(0) = r'(0) = 0, r''(0) = 2), gains k = (5, 6),
// η = (1, 1), α = (1/3, 1/2), λ = (4.4, 3), μ = (2, 4), k∞ = (0.5, 0.25), β = (2, 4/3), from
// e(0) = (8, −8) with I(0) = 0, v(0) = 0, so σ(0) = −8:
//   u0_ft = −5 ⌈8 + 8³⌋^(1/3) − 6 ⌈−8 − 8²⌋^(1/2) − 0.5·8² − 0.25 ⌈−8⌋^(4/3)
//         = −5·520^(1/3) + 6·√72 − 32 + 4
//   v     = u0_ft − 4.4 (2 ⌈−8⌋^(1/2) + 4 ⌈−8⌋^(3/2)) = u0_ft + 4.4 (2√8 + 4·8√8)
//   u(0)  = 3.5 (v + 2.8 cos 8 + 2)                    (explicit Euler: the law at t = 0)
TEST_F(VectorEngine, FixedTimeFirstControlMatchesAHandComputation) {
  const Problem p = shipped_fixed_time("robot_arm", "[0.5, 0.25]", "1.3333333333333333");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = options(p, SimulationMethod::euler, 1e-4, 0.01);
  o.record_trajectory = true;
  o.output_rate = 1e4;
  const double u0 = -5.0 * std::cbrt(520.0) + 6.0 * std::sqrt(72.0) - 28.0;
  const double v = u0 + 4.4 * (2.0 * std::sqrt(8.0) + 4.0 * 8.0 * std::sqrt(8.0));
  const double u = 3.5 * (v + 2.8 * std::cos(8.0) + 2.0);
  const auto [a, b] = both(loop, {8.0, -8.0}, o);
  for (const SimResult* r : {&a, &b}) {
    ASSERT_TRUE(r->trajectory.has_value());
    ASSERT_FALSE(r->trajectory->u.empty());
    EXPECT_EQ(r->trajectory->t[0], 0.0);
    EXPECT_NEAR(r->trajectory->u[0][0], u, 1e-12 * std::abs(u));
  }
}

// The dwell rule on the vector engine: a horizon that ends shortly after the entry into the ball
// gives not_settled with the entry time, as on the scalar engine; a dwell it meets confirms it.
TEST_F(VectorEngine, AnEntryTooLateToConfirmIsNotSettledAsOnTheScalarEngine) {
  const Problem p = shipped("robot_arm");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = options(p, SimulationMethod::euler, 1e-4, 20.0);
  ASSERT_TRUE(runs_on_vector_engine(loop, o));
  const std::vector<double> ic = ics_of(p, 1).back();
  const SimResult full = simulate(loop, ic, o);
  ASSERT_EQ(full.engine, SimEngine::vector_lanes);
  ASSERT_EQ(full.status, SimStatus::settled);
  const double entry = *full.settling_time;
  o.dwell = 0.5;
  o.horizon = entry + 0.25;
  const auto [late, late_scalar] = both(loop, ic, o);
  EXPECT_EQ(late.status, SimStatus::not_settled);
  ASSERT_TRUE(late.entered_at.has_value());
  EXPECT_EQ(*late.entered_at, entry);
  EXPECT_EQ(late_scalar.status, SimStatus::not_settled);
  ASSERT_TRUE(late_scalar.entered_at.has_value());
  EXPECT_LE(std::abs(*late_scalar.entered_at - entry), 1.0001e-4);
  o.dwell = 0.25;
  const SimResult confirmed = simulate(loop, ic, o);
  ASSERT_EQ(confirmed.status, SimStatus::settled);
  EXPECT_EQ(*confirmed.settling_time, entry);
}

TEST_F(VectorEngine, HugeAnglesAgreeWithTheScalarEngine) {
  // |x1| > 2^19 π/2 needs the long range reduction (lane_math.hpp's SLEEF sincos does it lane by
  // lane): a block mixing such lanes with ordinary ones agrees with the scalar engine as well.
  const Problem p = shipped("robot_arm");
  const ClosedLoop loop = make_closed_loop(p);
  for (SimulationMethod m : kMethods) {
  SimOptions o = options(p, m, 1e-4, 0.05);
  o.divergence_limit = 1e9;
  std::vector<BatchJob> jobs = {{{2e6, 1.0}, nullptr}, {{-3e7, 0.0}, nullptr}, {{1.0, -2.0}, nullptr},
                                {{5e5, 3.0}, nullptr}};
  const BatchSummary s = simulate_batch(loop, jobs, o, 1);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const SimResult b = simulate(loop, jobs[i].e0, scalar(o));
    const std::string what = "ic " + ::testing::PrintToString(jobs[i].e0);
    EXPECT_EQ(s.results[i].engine, SimEngine::vector_lanes) << what;
    EXPECT_EQ(b.engine, SimEngine::scalar_fixed_step) << what;
    EXPECT_EQ(s.results[i].status, b.status) << what;
    EXPECT_EQ(s.results[i].steps, b.steps) << what;
    expect_rel(s.results[i].peak_u, b.peak_u, 1e-8, what + " peak_u");
    expect_rel(s.results[i].itae, b.itae, 1e-8, what + " itae");
  }
  }
}

// 143 jobs (blocks of 64 on one thread, a partial last vector) in a batch on 1 and 2 threads:
// every job equals its lone run to the bit, both on the vector engine; the options must make some
// lanes end at the start and some in the middle of the run (compaction).
void expect_batches_give_lone_runs(const Problem& p, const ClosedLoop& loop, const SimOptions& o,
                                   const std::string& what) {
  std::vector<BatchJob> jobs;
  for (const auto& ic : ics_of(p, 140)) jobs.push_back({ic, nullptr});
  for (int threads : {1, 2}) {
    const BatchSummary s = simulate_batch(loop, jobs, o, threads);
    int diverged = 0, late = 0;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const SimResult lone = simulate(loop, jobs[i].e0, o);
      const SimResult& r = s.results[i];
      EXPECT_EQ(r.engine, SimEngine::vector_lanes) << i;
      EXPECT_EQ(lone.engine, SimEngine::vector_lanes) << i;
      diverged += r.status == SimStatus::diverged;
      late += r.status == SimStatus::diverged && r.steps > 0;
      testing::expect_same_results(r, lone, what + ", " + std::to_string(threads) + " threads, job " + std::to_string(i));
    }
    EXPECT_GT(diverged, late) << what << ": the case needs lanes that end at the start";
    EXPECT_GT(late, 0) << what << ": the case needs lanes that end in the middle of the run";
  }
}

TEST_F(VectorEngine, ABatchOfAnySizeGivesEveryJobItsLoneRun) {
  // Blocks of up to 64 lanes, a partial last vector, lanes that end early (beyond the divergence
  // limit at the start; NaN in d(t, x) from t = 0.3 where x1 > 0) and are replaced by the last
  // running lane: every job equals its lone run to the bit.
  const Problem p = shipped_with_d("robot_arm", "t > 0.3 ? (x1 > 0 ? sqrt(-1) : 2) : 2");
  const ClosedLoop loop = make_closed_loop(p);
  for (SimulationMethod m : kMethods) {
    SimOptions o = options(p, m, 1e-3, 2.0);
    o.divergence_limit = 90.0;  // starts beyond it end at once, the x2 transients of others later
    expect_batches_give_lone_runs(p, loop, o, method_name(m));
  }
}

// Faults through the problem's disturbance: the statuses and the steps at which runs stop are
// those of the scalar engine.
struct Fault {
  const char* problem;
  const char* d;
  SimStatus status;
};

TEST_F(VectorEngine, FaultsDivergenceAndWorkLimitEndRunsAsOnTheScalarEngine) {
  const Fault faults[] = {
      {"robot_arm", "t > 0.5 ? sqrt(-1) : 2", SimStatus::diverged},       // NaN in d(t)
      {"robot_arm", "x1 > 0 ? 1/0 : 2", SimStatus::diverged},             // inf in d(t, x)
      {"robot_arm", "2 + 4*sin(t/2) + 0.01*x2", SimStatus::not_settled},  // d(t, x), per lane
      {"car", "t > 0.5 ? sqrt(-1) : 2", SimStatus::diverged},
      {"car", "2 + 0.2*sin(t) + 0.01*x3", SimStatus::not_settled},
  };
  for (const Fault& f : faults) {
    const Problem p = shipped_with_d(f.problem, f.d);
    ASSERT_EQ(p.disturbance.d, f.d);
    const ClosedLoop loop = make_closed_loop(p);
    for (SimulationMethod m : kMethods)
    for (const auto& ic : ics_of(p, 3)) {
      const SimOptions o = options(p, m, 1e-3, 1.0);
      const std::string what = std::string(f.problem) + " " + method_name(m) + " d = " + f.d;
      const auto [a, b] = both(loop, ic, o);
      EXPECT_EQ(a.status, b.status) << what;
      EXPECT_EQ(a.steps, b.steps) << what;
      EXPECT_EQ(a.t_end, b.t_end) << what;
      if (f.status != SimStatus::diverged || ic[0] > 0.0) {
        EXPECT_EQ(a.status, f.status) << what;
      }
      if (b.status == SimStatus::diverged) {
        EXPECT_EQ(a.message.substr(0, a.message.find(':')), b.message.substr(0, b.message.find(':')))
            << what;
      }
    }
  }
  // Divergence limit and work limit.
  const Problem arm = shipped("robot_arm");
  const ClosedLoop loop = make_closed_loop(arm);
  for (SimulationMethod m : kMethods) {
  SimOptions o = options(arm, m, 1e-3, 2.0);
  o.divergence_limit = 99.0;
  const auto [a, b] = both(loop, {-100.0, -30.0}, o);
  EXPECT_EQ(a.status, SimStatus::diverged);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.message, b.message);
  o = options(arm, m, 1e-3, 2.0);
  o.settings.max_steps = 700;
  const auto [c, d] = both(loop, {-100.0, -30.0}, o);
  EXPECT_EQ(c.status, SimStatus::work_limit);
  EXPECT_EQ(c.steps, 700);
  EXPECT_EQ(c.message, d.message);
  expect_rel(c.itae, d.itae, 1e-8, "work_limit itae");
  }
}

// Saturation is per input: the helicopter from its shipped start needs |u1| ≈ 2.5 and
// |u2| ≈ 4.1 (volts); with u_limit = (3, 1) input 2 is clamped at 1 and input 1 is not, on both
// engines (a lane kernel that applied one limit to every input would clamp u2 at 3 or u1 at 1).
TEST_F(VectorEngine, SaturatesEachInputAtItsOwnLimit) {
  const Problem heli = shipped("helicopter");
  const ClosedLoop loop = make_closed_loop(heli);
  for (SimulationMethod m : kMethods) {
    SimOptions o = options(heli, m, 1e-4, 2.0);
    o.settings.u_limit = {3.0, 1.0};
    o.record_trajectory = true;
    o.output_rate = 1e4;
    const auto [a, b] = both(loop, heli.scenario.ics.at(0), o);
    for (const SimResult* r : {&a, &b}) {
      ASSERT_TRUE(r->trajectory.has_value()) << method_name(m);
      double u1 = 0.0, u2 = 0.0;
      for (const auto& u : r->trajectory->u) {
        u1 = std::max(u1, std::abs(u.at(0)));
        u2 = std::max(u2, std::abs(u.at(1)));
      }
      EXPECT_EQ(u2, 1.0) << method_name(m) << " engine " << static_cast<int>(r->engine);
      EXPECT_GT(u1, 1.0) << method_name(m) << " engine " << static_cast<int>(r->engine);
      EXPECT_LT(u1, 3.0) << method_name(m) << " engine " << static_cast<int>(r->engine);
    }
    expect_rel(a.peak_u, b.peak_u, 1e-8, method_name(m) + " peak_u");
  }
}

TEST_F(VectorEngine, SaturationAndTheCarsSingularActuatorMap) {
  for (SimulationMethod m : kMethods) {
  const Problem arm = shipped("robot_arm");
  SimOptions o = options(arm, m, 1e-4, 10.0);
  o.settings.u_limit = {2000.0};
  const ClosedLoop loop = make_closed_loop(arm);
  const auto [a, b] = both(loop, {-100.0, -30.0}, o);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.peak_u, 2000.0);
  EXPECT_EQ(b.peak_u, 2000.0);
  expect_rel(a.itae, b.itae, 1e-8, "saturated itae");
  // The car started near the edge of its reachable set steers until A = cos ψ + G' sin ψ or
  // cos θ hits trouble on some starts: whatever the scalar engine reports, the vector one does.
  const Problem car = shipped("car");
  const ClosedLoop cl = make_closed_loop(car);
  SimOptions oc = options(car, m, 1e-3, 5.0);
  for (const std::vector<double>& ic : {std::vector<double>{0.0, 11.0, 0.0},
                                       std::vector<double>{0.0, -11.0, 400.0},
                                       std::vector<double>{10.0, 8.0, -300.0}}) {
    const auto [x, y] = both(cl, ic, oc);
    EXPECT_EQ(x.status, y.status) << ::testing::PrintToString(ic);
    EXPECT_EQ(x.steps, y.steps) << ::testing::PrintToString(ic);
  }
  }
}

// The comparison laws of order ≥ 2 (controllers/comparison_laws.hpp) on every shipped plant whose
// loops have an order the law supports (the arm's and the helicopter's loops are of order 2, the
// car's of order 3), each with the registry's example gains for that order on every loop.
struct ComparisonCase {
  std::string plant;
  int order;  ///< of every loop of the plant
  std::string law;
};

std::vector<ComparisonCase> comparison_cases() {
  std::vector<ComparisonCase> out;
  for (const auto& [plant, order] : {std::pair<std::string, int>{"robot_arm", 2}, {"car", 3}, {"helicopter", 2}})
    for (const std::string law : {"linear", "twisting", "ctsmc", "hostc", "nested_hosm", "quasi_continuous"})
      if (!find_controller_kind(law)->example(order).kind.empty()) out.push_back({plant, order, law});
  return out;
}

Problem with_law(const ComparisonCase& c) {
  Problem p = shipped(c.plant);
  for (ControllerSpec& spec : p.controllers) spec = find_controller_kind(c.law)->example(c.order);
  return p;
}

TEST_F(VectorEngine, RunsEveryComparisonLawOnEulerAndImplicit) {
  const std::vector<ComparisonCase> cases = comparison_cases();
  EXPECT_EQ(cases.size(), 15u) << "linear, hostc, nested_hosm on three plants; twisting, ctsmc, "
                                  "quasi_continuous on the two of order 2";
  for (const ComparisonCase& c : cases) {
    const Problem p = with_law(c);
    const ClosedLoop loop = make_closed_loop(p);
    for (SimulationMethod m : kMethods) {
      const SimOptions o = options(p, m, 1e-3, 1.0);
      EXPECT_TRUE(runs_on_vector_engine(loop, o)) << c.law << " on " << c.plant << " " << method_name(m);
      EXPECT_FALSE(runs_on_vector_engine(loop, scalar(o))) << c.law << " on " << c.plant;
    }
    EXPECT_TRUE(runs_on_vector_engine(loop, options(p, SimulationMethod::sampled, 1e-3, 1.0))) << c.law;
  }
}

// How closely a comparison law's two runs agree (the file comment's reasoning, for these laws):
//  - linear, twisting, nested_hosm on every plant, hostc and quasi_continuous on the arm and the
//    car: their switchings are decided by values that agree to an ulp or exactly, and nothing
//    on lanes departs from the scalar run by more than rounding (observed: ∫u², ITAE, TV, states
//    ≤ 1e-14 relative, twisting and nested_hosm bit for bit): the file's smooth tolerances.
//  - ctsmc (sign φ_L in its integrator, φ_L through pow on lanes) and hostc on the helicopter
//    (sign x1 in its integrator, the plant's sin/cos): a sign decided at an ulp from 0 flips on
//    one engine only, and from there the two chatter apart within the chattering band: ∫u² and
//    ITAE to 1e-4 relative (observed ≤ 2.2e-5), TV (made of the chattering) to 5e-2 (observed
//    ≤ 8e-3 with the earlier lane power, 2.2e-2 for ctsmc on the helicopter with the current one), the states to
//    1e-4 relative from the start (observed ≤ 4.9e-5), settling within 5 steps: where the runs
//    chatter apart, the last entry into the ε-ball is decided by states that differ by that much
//    (observed: 3 steps for ctsmc on the arm from (−3.8, 21.06) since the lane power's last-ulp
//    change, equal before).
//  - quasi_continuous on the helicopter: the law chatters over its whole range ±a at the origin,
//    within the first second, so the two runs are two samples of the same chattering: ∫u² and TV
//    (made of that chattering) to 0.3 — observed 5.1e-2 and 4.2e-2 over the 4 s horizon, 8.3e-2
//    and 0.16 over the sanitizer build's 1 s, where less of the chattering averages out —,
//    ITAE to 1e-2 (observed 1.8e-3), peak |u| (just below the saturation at 6) to 1e-6
//    (observed 3.3e-7), states to 1e-2 relative (observed 1.9e-3), and settling with ε = 0.05,
//    above the chattering band, within one step.
struct ComparisonTolerance {
  double smooth = 1e-8, peak_u = 1e-8, tv = 1e-3;
  double u2 = -1;                          ///< ∫u² when it differs from `smooth` (< 0: smooth)
  double x_before = 1e-9, x_after = 1e-5;  ///< before / after the first sign change of u
  double eps = 0;                          ///< > 0: settle to this ε instead of the problem's
  double settle_steps = 1;                 ///< settling times within this many steps
};

ComparisonTolerance comparison_tolerance(const ComparisonCase& c) {
  if (c.law == "ctsmc" || (c.law == "hostc" && c.plant == "helicopter"))
    return {1e-4, 1e-8, 5e-2, -1, 1e-4, 1e-4, 0, 5};
  if (c.law == "quasi_continuous" && c.plant == "helicopter") return {1e-2, 1e-6, 0.3, 0.3, 1e-2, 1e-2, 0.05};
  return {};
}

void expect_rel_if(double a, double b, double tol, double* worst, const std::string& what) {
  expect_rel(a, b, tol, what);
  *worst = std::max(*worst, std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300}));
}

// Every comparison law on lanes against the scalar engine, both methods (no law here has a
// super-twisting part, so `implicit` is explicit Euler on both engines, which is checked), from
// the problem's starts, its box corner and one more (light: none), within the tolerances above.
TEST_F(VectorEngine, ComparisonLawsAgreeWithTheScalarEngine) {
  for (const ComparisonCase& c : comparison_cases()) {
    const Problem p = with_law(c);
    const ClosedLoop loop = make_closed_loop(p);
    const ComparisonTolerance tol = comparison_tolerance(c);
    const double h = 1e-4;
    for (SimulationMethod m : kMethods) {
      SimOptions o = options(p, m, h, testing::full_or_light(4.0, 1.0));
      o.record_trajectory = true;
      o.output_rate = 50.0;
      if (tol.eps > 0) o.eps = tol.eps;
      SimOptions oe = o;
      oe.settings.method = SimulationMethod::euler;
      double worst[6] = {};  // relative: peak |u|, ∫u², ITAE, TV, states before / after switching
      for (const auto& ic : ics_of(p, testing::full_or_light(1, 0))) {
        const std::string what = c.law + " on " + c.plant + " " + method_name(m) + " ic " +
                                 ::testing::PrintToString(ic);
        const auto [a, b] = both(loop, ic, o);
        if (m == SimulationMethod::implicit) {
          EXPECT_EQ(a.itae, simulate(loop, ic, oe).itae) << what << ": implicit is Euler here";
        }
        ASSERT_EQ(a.status, b.status) << what;
        EXPECT_EQ(a.steps, b.steps) << what;
        ASSERT_EQ(a.settling_time.has_value(), b.settling_time.has_value()) << what;
        if (a.settling_time) {
          EXPECT_LE(std::abs(*a.settling_time - *b.settling_time), (tol.settle_steps + 1e-4) * h) << what;
        }
        expect_rel_if(a.peak_u, b.peak_u, tol.peak_u, &worst[0], what + " peak_u");
        expect_rel_if(a.integral_u2, b.integral_u2, tol.u2 < 0 ? tol.smooth : tol.u2, &worst[1], what + " integral_u2");
        expect_rel_if(a.itae, b.itae, tol.smooth, &worst[2], what + " itae");
        expect_rel_if(a.total_variation, b.total_variation, tol.tv, &worst[3], what + " total_variation");
        ASSERT_TRUE(a.trajectory && b.trajectory) << what;
        const Trajectory &ta = *a.trajectory, &tb = *b.trajectory;
        ASSERT_EQ(ta.t.size(), tb.t.size()) << what;
        bool switched = false;
        for (std::size_t j = 0; j < ta.t.size(); ++j) {
          ASSERT_EQ(ta.t[j], tb.t[j]) << what;
          for (std::size_t i = 0; i < tb.u[j].size(); ++i)
            switched = switched || (j > 0 && (tb.u[j][i] > 0.0) != (tb.u[j - 1][i] > 0.0));
          for (std::size_t i = 0; i < ta.x[j].size(); ++i) {
            const double d = std::abs(ta.x[j][i] - tb.x[j][i]) / (1.0 + std::abs(tb.x[j][i]));
            worst[switched ? 5 : 4] = std::max(worst[switched ? 5 : 4], d);
            EXPECT_LE(d, switched ? tol.x_after : tol.x_before) << what << " x" << i + 1 << " at t = " << ta.t[j];
          }
        }
      }
      // The observed values the tolerances above quote (printed for the record).
      std::printf("observed %s on %s %s: peak_u %.1e u2 %.1e itae %.1e tv %.1e x %.1e / %.1e\n",
                  c.law.c_str(), c.plant.c_str(), method_name(m).c_str(), worst[0], worst[1],
                  worst[2], worst[3], worst[4], worst[5]);
    }
  }
}

// A discontinuous law with state (ctsmc, helicopter) and one without (nested_hosm, car) in
// batches: every job equals its lone run to the bit, on one thread and on two.
TEST_F(VectorEngine, ComparisonLawBatchesGiveEveryJobItsLoneRun) {
  for (const ComparisonCase& c : {ComparisonCase{"helicopter", 2, "ctsmc"}, ComparisonCase{"car", 3, "nested_hosm"}}) {
    const Problem p = with_law(c);
    const ClosedLoop loop = make_closed_loop(p);
    const SimOptions o = options(p, SimulationMethod::euler, 1e-3, testing::full_or_light(2.0, 0.5));
    std::vector<BatchJob> jobs;
    for (const auto& ic : ics_of(p, 18)) jobs.push_back({ic, nullptr});
    for (int threads : {1, 2}) {
      const BatchSummary s = simulate_batch(loop, jobs, o, threads);
      for (std::size_t i = 0; i < jobs.size(); ++i) {
        const SimResult lone = simulate(loop, jobs[i].e0, o);
        const SimResult& r = s.results[i];
        EXPECT_EQ(r.engine, SimEngine::vector_lanes) << c.law << " " << i;
        testing::expect_same_results(r, lone, c.law + " on " + c.plant + " job " + std::to_string(i));
      }
    }
  }
}


// ---- Chain plants from expressions (f, g, d compiled: lib/include/uchosma/expr/codegen.hpp).
// The compiled double and lane functions follow the same operations as muparser except the
// lane transcendental functions (SLEEF, ≤ 1 ulp, as the arm's cos), so the file's tolerances
// apply. The shipped chain problems: mass_spring_friction (tanh of the state), chain3 (order 3,
// d = 0.2 sin t), double_integrator (d = sin t), and a pendulum (sin x1 in f) written here.
Problem pendulum_chain() {
  return parse_problem(R"TOML(name = "pendulum_chain"
[plant]
kind = "chain"
order = 2
f = "-9.81*sin(x1) - 0.2*x2"
g = "1/(1 + 0.1*x1^2)"
[disturbance]
d = "0.5*sin(2*t) + 0.1*x2"
Delta = 20.0
[controller]
kind = "uchosma"
alpha = 0.75
k = [6.0, 6.0]
chi = [3.0, 3.0]
lambda = [12.0, 40.0]
mu = [1.0, 1.0]
[scenario]
ic_box = [[-1.0, 1.0], [-1.0, 1.0]]
grid = [3, 3]
horizon = 10.0
eps = 1e-3
[simulation]
method = "implicit"
step = 1e-4
)TOML", "pendulum_chain.toml");
}

std::vector<std::pair<std::string, Problem>> chain_problems() {
  std::vector<std::pair<std::string, Problem>> out;
  for (const std::string name : {"mass_spring_friction", "chain3", "double_integrator"})
    out.emplace_back(name, shipped(name));
  out.emplace_back("pendulum_chain", pendulum_chain());
  return out;
}

TEST_F(VectorEngine, RunsChainPlantsFromExpressionsOnEulerAndImplicit) {
  for (const auto& [name, p] : chain_problems()) {
    const ClosedLoop loop = make_closed_loop(p);
    for (SimulationMethod m : kMethods) {
      const SimOptions o = options(p, m, 1e-3, 1.0);
      ASSERT_TRUE(runs_on_vector_engine(loop, o)) << name << " " << method_name(m);
      EXPECT_FALSE(runs_on_vector_engine(loop, scalar(o))) << name;
    }
    // `sampled`: on the lanes, by RK4 (d is compiled with f, g) or, for the chains whose x_n'
    // depends on t only (constant f, g), in closed form, as run_sampled; CVODE on the scalar engine.
    SimOptions so = options(p, SimulationMethod::sampled, 1e-3, 1.0);
    EXPECT_TRUE(runs_on_vector_engine(loop, so)) << name;
    so.force_ode_solver = true;
    EXPECT_TRUE(runs_on_vector_engine(loop, so)) << name;
    so.settings.plant_integrator = PlantIntegrator::cvode;
    EXPECT_FALSE(runs_on_vector_engine(loop, so)) << name;
  }
  // What the syntax tree does not cover (here nesting deeper than expr::kMaxDepth) runs through
  // muparser, on the scalar engine.
  const Problem q = shipped_with_d("double_integrator", std::string(101, '(') + "t > 0.3 ? 1 : 2" + std::string(101, ')'));
  EXPECT_FALSE(runs_on_vector_engine(make_closed_loop(q), options(q, SimulationMethod::euler, 1e-3, 1.0)));
}

// Comparisons, &&, || and ?: in f and d are compiled (problems/README.md "Compiled
// expressions"): the closed loop runs on the lanes, where each lane selects its own branch, and
// agrees with the scalar engine (muparser) within the tolerances of ChainPlantsAgreeWithTheScalarEngine.
TEST_F(VectorEngine, ChainPlantsWithConditionsRunOnTheLanesAndAgree) {
  std::vector<std::pair<std::string, Problem>> cases;
  cases.reserve(2);  // no growth from an empty vector: GCC 12 warns falsely (-Warray-bounds) there
  cases.emplace_back("d piecewise in t and x", shipped_with_d("double_integrator", "t >= 1.5 ? -0.5 : (x1 > 0 && x2 > 0 ? 0.8 : -0.8)"));
  {
    std::ifstream in(std::string(UCHOSMA_PROBLEMS_DIR) + "/double_integrator.toml");
    std::stringstream text;
    text << in.rdbuf();
    // f = -0.5 |x2| + 0.2 [x1 < -1], written with ?: and a comparison
    const std::string edited = std::regex_replace(text.str(), std::regex("\nf = \"0\""),
                                                  "\nf = \"(x2 < 0 ? 0.5*x2 : -0.5*x2) + 0.2*(x1 < -1)\"");
    ASSERT_NE(edited, text.str());
    cases.emplace_back("f with ?: and <", parse_problem(edited, "double_integrator_cond.toml"));
  }
  for (const auto& [name, p] : cases) {
    const ClosedLoop loop = make_closed_loop(p);
    const double h = 1e-4;
    for (SimulationMethod m : kMethods) {
      SimOptions o = options(p, m, h, testing::full_or_light(4.0, 2.0));
      ASSERT_TRUE(runs_on_vector_engine(loop, o)) << name << " " << method_name(m);
      for (const auto& ic : ics_of(p, testing::full_or_light(3, 1))) {
        const std::string what = name + " " + method_name(m) + " ic " + ::testing::PrintToString(ic);
        const auto [a, b] = both(loop, ic, o);
        const bool euler = m == SimulationMethod::euler;
        ASSERT_NO_FATAL_FAILURE(expect_engines_agree(a, b, h, euler ? 5e-6 : 1e-8, what, euler ? 1e-2 : 1e-3));
      }
    }
  }
}

TEST_F(VectorEngine, ChainPlantsAgreeWithTheScalarEngine) {
  for (const auto& [name, p] : chain_problems()) {
    const ClosedLoop loop = make_closed_loop(p);
    const double h = 1e-4;
    for (SimulationMethod m : kMethods) {
      SimOptions o = options(p, m, h, testing::full_or_light(10.0, 1.0));
      o.record_trajectory = true;
      o.output_rate = 50.0;
      for (const auto& ic : ics_of(p, testing::full_or_light(3, 0))) {
        const std::string what = name + " " + method_name(m) + " ic " + ::testing::PrintToString(ic);
        const auto [a, b] = both(loop, ic, o);
        // Under explicit Euler the sliding regime chatters, and here the lanes differ from the
        // scalar engine by an ulp in a function of the state or of t itself (SLEEF's tanh, sin:
        // the compiled d(t) is evaluated per lane, where the arm's d(t) is one muparser value
        // for all lanes), so from the first flip the two chatter apart: TV to 1e-2 relative
        // (observed ≤ 2.3e-3), sup σ after settling — the chattering band, ~2e-7 — to 20 %
        // (observed ≤ 7.6 %), and ∫u², ITAE, which integrate that band, to 5e-6 relative
        // (observed ≤ 8.1e-7, mass_spring_friction's λ2 = 125). Under `implicit` σ is 0 after
        // settling up to rounding (~1e-19): an absolute 1e-15 there, and 1e-8 for ∫u², ITAE.
        const bool euler = m == SimulationMethod::euler;
        ASSERT_NO_FATAL_FAILURE(expect_engines_agree(a, b, h, euler ? 5e-6 : 1e-8, what, euler ? 1e-2 : 1e-3));
        EXPECT_LE(std::abs(a.sup_sigma_after_settling - b.sup_sigma_after_settling),
                  0.2 * std::max(a.sup_sigma_after_settling, b.sup_sigma_after_settling) + 1e-15)
            << what << " sup_sigma " << a.sup_sigma_after_settling << " vs " << b.sup_sigma_after_settling;
        ASSERT_TRUE(a.trajectory && b.trajectory) << what;
        const Trajectory &ta = *a.trajectory, &tb = *b.trajectory;
        ASSERT_EQ(ta.t.size(), tb.t.size()) << what;
        for (std::size_t k = 0; k < ta.t.size(); ++k)
          for (std::size_t j = 0; j < ta.x[k].size(); ++j)
            EXPECT_LE(std::abs(ta.x[k][j] - tb.x[k][j]), 1e-5 * std::max(1.0, std::abs(tb.x[k][j])))
                << what << " x" << j + 1 << " at t = " << ta.t[k];
      }
    }
  }
}

TEST_F(VectorEngine, ChainBatchesGiveEveryJobItsLoneRunOnAnyThreadCount) {
  const Problem p = pendulum_chain();
  const ClosedLoop loop = make_closed_loop(p);
  for (SimulationMethod m : kMethods) {
    SimOptions o = options(p, m, 1e-3, testing::full_or_light(2.0, 0.5));
    o.divergence_limit = 30.0;  // a few starts of the wider box below diverge
    std::vector<BatchJob> jobs;
    for (const auto& ic : ics_of(p, 70)) jobs.push_back({{3 * ic[0], 20 * ic[1]}, nullptr});
    for (int threads : {1, 2}) {
      const BatchSummary s = simulate_batch(loop, jobs, o, threads);
      for (std::size_t i = 0; i < jobs.size(); ++i) {
        const SimResult lone = simulate(loop, jobs[i].e0, o);
        EXPECT_EQ(s.results[i].engine, SimEngine::vector_lanes) << i;
        EXPECT_EQ(lone.engine, SimEngine::vector_lanes) << i;
        testing::expect_same_results(s.results[i], lone, method_name(m) + " " + std::to_string(i));
      }
    }
  }
}

// ---- Chains of order 5 and 6 (ChainModel<5>, ChainModel<6>): x_n' = u + 0.2 sin t under the laws
// of every order with the registry's example gains (UCHOSMA: k + χ the coefficients of (s + 3)^n),
// from starts in [−0.5, 0.5]^n. The same equations as the shorter chains, so their tolerances.
Problem long_chain(int n, const std::string& law) {
  const ControllerSpec spec = find_controller_kind(law)->example(n);
  std::ostringstream text;
  text.precision(17);
  text << "name = \"chain" << n << "_" << law << "\"\n[plant]\nkind = \"chain\"\norder = " << n
       << "\nf = \"0\"\ng = \"1\"\n[disturbance]\nd = \"0.2*sin(t)\"\nDelta = 0.2\n[controller]\nkind = \""
       << spec.kind << "\"\n";
  for (const auto& [key, values] : spec.params) {
    text << key << " = [";
    for (std::size_t i = 0; i < values.size(); ++i) text << (i ? ", " : "") << values[i];
    text << "]\n";
  }
  text << "[scenario]\nic_box = [";
  for (int i = 0; i < n; ++i) text << (i ? ", " : "") << "[-0.5, 0.5]";
  text << "]\ngrid = [";
  for (int i = 0; i < n; ++i) text << (i ? ", " : "") << "2";
  text << "]\nhorizon = 10.0\neps = 1e-3\n[simulation]\nmethod = \"implicit\"\nstep = 1e-4\n";
  return parse_problem(text.str(), "chain" + std::to_string(n) + ".toml");
}

TEST_F(VectorEngine, ChainsOfOrderFiveAndSixRunOnLanesAndAgree) {
  for (int n : {5, 6}) {
    for (const std::string law : {"uchosma", "bhat_bernstein", "linear"}) {
      const Problem p = long_chain(n, law);
      const ClosedLoop loop = make_closed_loop(p);
      const double h = 1e-4;
      for (SimulationMethod m : kMethods) {
        SimOptions o = options(p, m, h, testing::full_or_light(10.0, 1.0));
        ASSERT_TRUE(runs_on_vector_engine(loop, o)) << law << " order " << n << " " << method_name(m);
        for (const auto& ic : ics_of(p, testing::full_or_light(2, 0))) {
          const std::string what = law + " order " + std::to_string(n) + " " + method_name(m) + " ic " +
                                   ::testing::PrintToString(ic);
          const auto [a, b] = both(loop, ic, o);
          const bool euler = m == SimulationMethod::euler;
          ASSERT_NO_FATAL_FAILURE(expect_engines_agree(a, b, h, euler ? 5e-6 : 1e-8, what, euler ? 1e-2 : 1e-3));
        }
      }
    }
  }
  // Order 7 has no lane model: the scalar engine runs it.
  const Problem p7 = long_chain(7, "linear");
  EXPECT_FALSE(runs_on_vector_engine(make_closed_loop(p7), options(p7, SimulationMethod::euler, 1e-3, 1.0)));
}

// ---- state_space plants (plants/state_space_model.hpp): the normal form found by GiNaC and
// compiled into one function (expr/codegen.hpp, the chain's pipeline), on StateSpaceModel<r>
// with the state padded to 4 rows. The same equations and compiled arithmetic as the chain
// plants, so the chain plants' tolerances apply. Plants: problems/pendulum_motor.toml (N = r = 3),
// pendulum_chain restated as physics (N = r = 2), two with internal dynamics (N = 3 and 4,
// r = 2), a fourth-order cascade under the linear law (N = r = 4) and a plant of relative degree 1
// under uniform_sta (N = 2, r = 1).
Problem state_space_problem(const std::string& name, const std::string& plant, const std::string& d,
                            const std::string& controller, const std::string& ic_box) {
  std::string grid = "[2";  // two points along each row of the box
  for (std::size_t rows = std::count(ic_box.begin(), ic_box.end(), '[') - 1; rows > 1; --rows) grid += ", 2";
  return parse_problem("name = \"" + name + "\"\n[plant]\nkind = \"state_space\"\n" + plant +
                           "\n[disturbance]\nd = \"" + d + "\"\nDelta = 20.0\n[controller]\n" + controller +
                           "\n[scenario]\nic_box = " + ic_box + "\ngrid = " + grid + "]" +
                           "\nhorizon = 10.0\neps = 1e-3\n[simulation]\nmethod = \"implicit\"\nstep = 1e-4\n",
                       name + ".toml");
}

const char* const kOrder2Uchosma =
    "kind = \"uchosma\"\nalpha = 0.75\nk = [6.0, 6.0]\nchi = [3.0, 3.0]\nlambda = [12.0, 40.0]\nmu = [1.0, 1.0]";

Problem internal_dynamics_3() {  // w: one internal direction, driven by u
  return state_space_problem("internal3",
                             "states = [\"p\", \"v\", \"w\"]\n"
                             "f = [\"v\", \"-2*p - 0.5*v + 0.3*sin(w)\", \"-w + 0.5*p\"]\n"
                             "g = [\"0\", \"1 + 0.1*p^2\", \"0.5\"]\noutput = \"p\"",
                             "0.5*sin(2*t) + 0.1*v", kOrder2Uchosma, "[[-1.0, 1.0], [-1.0, 1.0], [-0.5, 0.5]]");
}

Problem internal_dynamics_4() {  // w, q: two internal directions
  return state_space_problem("internal4",
                             "states = [\"p\", \"v\", \"w\", \"q\"]\n"
                             "f = [\"v\", \"-2*p - 0.5*v + 0.3*sin(w) + 0.1*q\", \"-w + 0.5*p\", \"-q + 0.2*w*v\"]\n"
                             "g = [\"0\", \"1\", \"0.5\", \"0\"]\noutput = \"p\"",
                             "0.5*sin(2*t)", kOrder2Uchosma,
                             "[[-1.0, 1.0], [-1.0, 1.0], [-0.5, 0.5], [-0.5, 0.5]]");
}

std::vector<std::pair<std::string, Problem>> state_space_problems() {
  std::vector<std::pair<std::string, Problem>> out;
  out.emplace_back("pendulum_motor", shipped("pendulum_motor"));
  out.emplace_back("pendulum_state_space",
                   state_space_problem("pendulum_state_space",
                                       "states = [\"p\", \"v\"]\nf = [\"v\", \"-9.81*sin(p) - 0.2*v\"]\n"
                                       "g = [\"0\", \"1/(1 + 0.1*p^2)\"]\noutput = \"p\"",
                                       "0.5*sin(2*t) + 0.1*v", kOrder2Uchosma, "[[-1.0, 1.0], [-1.0, 1.0]]"));
  out.emplace_back("internal3", internal_dynamics_3());
  out.emplace_back("internal4", internal_dynamics_4());
  out.emplace_back("cascade4_linear",
                   state_space_problem("cascade4_linear",
                                       "states = [\"q1\", \"q2\", \"q3\", \"q4\"]\n"
                                       "f = [\"q2\", \"q3\", \"q4\", \"-sin(q1) - 0.1*q4\"]\n"
                                       "g = [\"0\", \"0\", \"0\", \"1 + 0.2*cos(q2)\"]\noutput = \"q1\"",
                                       "0", "kind = \"linear\"\nk = [16.0, 32.0, 24.0, 8.0]",
                                       "[[-0.5, 0.5], [-0.5, 0.5], [-0.5, 0.5], [-0.5, 0.5]]"));
  // Relative degree 1 with one internal direction under uniform_sta (StateSpaceModel<1>): the
  // initial condition is the physical state and z2 = v + F (paper eq. 5).
  out.emplace_back("internal2_uniform_sta",
                   state_space_problem("internal2_uniform_sta",
                                       "states = [\"p\", \"w\"]\nf = [\"-p + 0.5*sin(w)\", \"-w + 0.3*p\"]\n"
                                       "g = [\"1\", \"0\"]\noutput = \"p\"",
                                       "1 + 0.5*sin(2*t)", "kind = \"uniform_sta\"\nlambda = [6.0, 8.0]\nmu = [1.0, 1.0]",
                                       "[[-1.0, 1.0], [-0.5, 0.5], [-2.0, 2.0]]"));
  return out;
}

TEST_F(VectorEngine, RunsStateSpacePlantsOnEulerAndImplicit) {
  for (const auto& [name, p] : state_space_problems()) {
    const ClosedLoop loop = make_closed_loop(p);
    ASSERT_EQ(p.plant->kind(), "state_space") << name;
    for (SimulationMethod m : kMethods) {
      const SimOptions o = options(p, m, 1e-3, 1.0);
      ASSERT_TRUE(runs_on_vector_engine(loop, o)) << name << " " << method_name(m);
      EXPECT_FALSE(runs_on_vector_engine(loop, scalar(o))) << name;
    }
    EXPECT_TRUE(runs_on_vector_engine(loop, options(p, SimulationMethod::sampled, 1e-3, 1.0))) << name;
  }
  // Relative degree 1 (a first-order loop, StateSpaceModel<1>) runs on the lanes; five states
  // stay on the scalar engine.
  const Problem r1 = state_space_problem("r1", "states = [\"p\", \"v\"]\nf = [\"-p\", \"-v + p\"]\n"
                                               "g = [\"1\", \"0\"]\noutput = \"p\"",
                                         "0", "kind = \"linear\"\nk = [2.0]", "[[-1.0, 1.0], [-1.0, 1.0]]");
  ASSERT_EQ(r1.plant->loops()[0].order, 1);
  for (SimulationMethod m : kMethods)
    EXPECT_TRUE(runs_on_vector_engine(make_closed_loop(r1), options(r1, m, 1e-3, 1.0))) << method_name(m);
  const Problem n5 = state_space_problem("n5", "states = [\"p\", \"v\", \"a\", \"b\", \"c\"]\n"
                                               "f = [\"v\", \"-p\", \"-a\", \"-b\", \"-c\"]\n"
                                               "g = [\"0\", \"1\", \"1\", \"1\", \"1\"]\noutput = \"p\"",
                                         "0", kOrder2Uchosma,
                                         "[[-1.0, 1.0], [-1.0, 1.0], [-0.1, 0.1], [-0.1, 0.1], [-0.1, 0.1]]");
  ASSERT_EQ(n5.plant->loops()[0].order, 2);
  EXPECT_FALSE(runs_on_vector_engine(make_closed_loop(n5), options(n5, SimulationMethod::euler, 1e-3, 1.0)));
}

TEST_F(VectorEngine, StateSpacePlantsAgreeWithTheScalarEngine) {
  for (const auto& [name, p] : state_space_problems()) {
    const ClosedLoop loop = make_closed_loop(p);
    const double h = 1e-4;
    for (SimulationMethod m : kMethods) {
      SimOptions o = options(p, m, h, testing::full_or_light(10.0, 1.0));
      o.record_trajectory = true;
      o.output_rate = 50.0;
      for (const auto& ic : ics_of(p, testing::full_or_light(2, 0))) {
        const std::string what = name + " " + method_name(m) + " ic " + ::testing::PrintToString(ic);
        const auto [a, b] = both(loop, ic, o);
        // The chain plants' tolerances (ChainPlantsAgreeWithTheScalarEngine above, and why).
        const bool euler = m == SimulationMethod::euler;
        ASSERT_NO_FATAL_FAILURE(expect_engines_agree(a, b, h, 1e-8, what, euler ? 1e-2 : 1e-3));
        EXPECT_LE(std::abs(a.sup_sigma_after_settling - b.sup_sigma_after_settling),
                  0.2 * std::max(a.sup_sigma_after_settling, b.sup_sigma_after_settling) + 1e-15)
            << what << " sup_sigma " << a.sup_sigma_after_settling << " vs " << b.sup_sigma_after_settling;
        ASSERT_TRUE(a.trajectory && b.trajectory) << what;
        const Trajectory &ta = *a.trajectory, &tb = *b.trajectory;
        ASSERT_EQ(ta.t.size(), tb.t.size()) << what;
        for (std::size_t k = 0; k < ta.t.size(); ++k) {
          ASSERT_EQ(ta.x[k].size(), static_cast<std::size_t>(p.plant->state_dim())) << what;  // not the padding
          for (std::size_t j = 0; j < ta.x[k].size(); ++j)
            EXPECT_LE(std::abs(ta.x[k][j] - tb.x[k][j]), 1e-5 * std::max(1.0, std::abs(tb.x[k][j])))
                << what << " x" << j + 1 << " at t = " << ta.t[k];
          for (std::size_t j = 0; j < ta.e[k].size(); ++j)
            EXPECT_LE(std::abs(ta.e[k][j] - tb.e[k][j]), 1e-5 * std::max(1.0, std::abs(tb.e[k][j])))
                << what << " e" << j + 1 << " at t = " << ta.t[k];
        }
      }
    }
  }
}

// r < N: the internal directions are integrated on the lanes with the chain (the padding rows
// past N are not). Their motion is not controlled, so it is checked against the scalar engine
// and against its own closed form: w' = −w + 0.5 p + 0.5 (u + d) is driven by the input.
TEST_F(VectorEngine, StateSpaceInternalDynamicsRunOnLanes) {
  for (const Problem& p : {internal_dynamics_3(), internal_dynamics_4()}) {
    ASSERT_LT(p.plant->loops()[0].order, p.plant->state_dim());
    const ClosedLoop loop = make_closed_loop(p);
    for (SimulationMethod m : kMethods) {
      SimOptions o = options(p, m, 1e-4, testing::full_or_light(4.0, 1.0));
      o.record_trajectory = true;
      o.output_rate = 100.0;
      std::vector<double> ic(static_cast<std::size_t>(p.plant->state_dim()), 0.0);
      ic[0] = 0.8;
      ic[2] = 0.4;  // w(0)
      const auto [a, b] = both(loop, ic, o);
      ASSERT_EQ(a.status, b.status) << p.name;
      const Trajectory &ta = *a.trajectory, &tb = *b.trajectory;
      ASSERT_EQ(ta.t.size(), tb.t.size());
      double moved = 0.0;
      for (std::size_t k = 0; k < ta.t.size(); ++k)
        for (std::size_t j = 2; j < ta.x[k].size(); ++j) {
          EXPECT_LE(std::abs(ta.x[k][j] - tb.x[k][j]), 1e-5 * std::max(1.0, std::abs(tb.x[k][j])))
              << p.name << " " << method_name(m) << " internal x" << j + 1 << " at t = " << ta.t[k];
          moved = std::max(moved, std::abs(ta.x[k][j] - ic[j]));
        }
      EXPECT_GT(moved, 0.05) << p.name << ": the internal state must move";
      // w' from the recorded points (central differences at 100 Hz) against the equation at the
      // recorded input, where u is smooth (the first second, before the sliding regime).
      for (std::size_t k = 1; k + 1 < ta.t.size() && ta.t[k] < 0.5; ++k) {
        const double dw = (ta.x[k + 1][2] - ta.x[k - 1][2]) / (ta.t[k + 1] - ta.t[k - 1]);
        const double d = p.name == "internal3" ? 0.5 * std::sin(2 * ta.t[k]) + 0.1 * ta.x[k][1] : 0.5 * std::sin(2 * ta.t[k]);
        const double rhs = -ta.x[k][2] + 0.5 * ta.x[k][0] + 0.5 * (ta.u[k][0] + d);
        EXPECT_NEAR(dw, rhs, 0.05 * (1.0 + std::abs(rhs))) << p.name << " at t = " << ta.t[k];
      }
    }
  }
}

TEST_F(VectorEngine, StateSpaceBatchesGiveEveryJobItsLoneRunOnAnyThreadCount) {
  for (const Problem& p : {shipped("pendulum_motor"), internal_dynamics_4()}) {
    const ClosedLoop loop = make_closed_loop(p);
    for (SimulationMethod m : kMethods) {
      SimOptions o = options(p, m, 1e-3, testing::full_or_light(2.0, 0.5));
      o.divergence_limit = 3.0;  // starts of the wider box below beyond it end at once
      std::vector<BatchJob> jobs;
      for (auto ic : ics_of(p, 70)) {
        for (double& c : ic) c *= 8.0;
        jobs.push_back({ic, nullptr});
      }
      for (int threads : {1, 2}) {
        const BatchSummary s = simulate_batch(loop, jobs, o, threads);
        int ended_early = 0;
        for (std::size_t i = 0; i < jobs.size(); ++i) {
          const SimResult lone = simulate(loop, jobs[i].e0, o);
          EXPECT_EQ(s.results[i].engine, SimEngine::vector_lanes) << i;
          EXPECT_EQ(lone.engine, SimEngine::vector_lanes) << i;
          ended_early += lone.status == SimStatus::diverged;
          testing::expect_same_results(s.results[i], lone, p.name + " " + method_name(m) + " " + std::to_string(i));
        }
        EXPECT_GT(ended_early, 0) << p.name << ": the case needs lanes that end early";
      }
    }
  }
}

// The shipped problem's worst case over its grid (27 physical starts, 10 s, implicit 1e-4): the
// same job and settling time within one step on both engines.
TEST_F(VectorEngine, PendulumMotorsWorstCaseIsTheSameOnBothEngines) {
  const Problem p = shipped("pendulum_motor");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sim_options_from_problem(p);
  o.horizon = testing::full_or_light(o.horizon, 2.0);
  std::vector<BatchJob> jobs;
  for (const auto& ic : p.scenario.initial_conditions()) jobs.push_back({ic, nullptr});
  ASSERT_EQ(jobs.size(), 27u);
  const BatchSummary v = simulate_batch(loop, jobs, o, 2), s = simulate_batch(loop, jobs, scalar(o), 2);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    ASSERT_EQ(v.results[i].engine, SimEngine::vector_lanes) << i;
    ASSERT_EQ(s.results[i].engine, SimEngine::scalar_fixed_step) << i;
    EXPECT_EQ(v.results[i].status, s.results[i].status) << i;
  }
  EXPECT_EQ(v.worst_job, s.worst_job);
  if (std::isfinite(s.worst_settling_time) || std::isfinite(v.worst_settling_time)) {
    EXPECT_LE(std::abs(v.worst_settling_time - s.worst_settling_time), 1.0001 * o.settings.step)
        << v.worst_settling_time << " vs " << s.worst_settling_time;
  }
  if (!testing::kSanitizedBuild) {
    EXPECT_TRUE(std::isfinite(v.worst_settling_time)) << "every start settles within 10 s";
  }
}

// b = L_g L_f h = p + 0.2 vanishes at p = −0.2 (from the start), and a b that vanishes at t = 1:
// the lanes stop the run as singular_input with the scalar engine's message (stop_failed_run).
TEST_F(VectorEngine, StateSpaceSingularInputMapOnLanesAsOnTheScalarEngine) {
  struct Case {
    const char* g2;
    std::vector<double> ic;
    double t_end;
  };
  for (const Case& c : {Case{"p + 0.2", {-0.2, 0.0}, 0.0},
                        Case{"sign(1 - t) + abs(sign(1 - t))", {0.5, 0.5}, 1.0}}) {
    const Problem p = state_space_problem("singular", std::string("states = [\"p\", \"v\"]\nf = [\"v\", \"-p\"]\n"
                                                                  "g = [\"0\", \"") + c.g2 + "\"]\noutput = \"p\"",
                                          "0", kOrder2Uchosma, "[[-1.0, 1.0], [-1.0, 1.0]]");
    const ClosedLoop loop = make_closed_loop(p);
    for (SimulationMethod m : kMethods) {
      const SimOptions o = options(p, m, 1e-3, 2.0);
      const auto [a, b] = both(loop, c.ic, o);
      EXPECT_EQ(a.status, SimStatus::singular_input) << c.g2 << " " << method_name(m) << ": " << a.message;
      EXPECT_EQ(a.status, b.status) << c.g2;
      EXPECT_EQ(a.steps, b.steps) << c.g2;
      EXPECT_NEAR(a.t_end, c.t_end, 1e-9) << c.g2;
      EXPECT_EQ(a.message, b.message) << c.g2;
      EXPECT_NE(a.message.find("singular input map, L_g L_f^1 h = 0 at t = "), std::string::npos) << a.message;
    }
  }
}
// ---- First-order loops under the super-twisting laws (SuperTwistingLoopModel, controllers/
// uchosma_loop.hpp: kinds uniform_sta and sta, paper eqs. 2–3) on ChainModel<1>, with the
// augmented settling coordinate z2 = v + F (paper eq. 5). problems/uniform_sta.toml and the same
// loop under the standard algorithm (μ1 = 1, μ2 = 0; λ2 μ1²/2 = 1.5 > Δ = 1). The plant has no
// transcendental function of the state and d(t) is one compiled sin per lane, so the file's
// tolerances apply.
Problem sta_problem() {
  std::ifstream in(std::string(UCHOSMA_PROBLEMS_DIR) + "/uniform_sta.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string edited = std::regex_replace(text.str(), std::regex("\nkind = \"uniform_sta\""), "\nkind = \"sta\"");
  edited = std::regex_replace(edited, std::regex("\nmu = \\[[^\\]]*\\]"), "");
  return parse_problem(edited, "sta.toml");
}

std::vector<std::pair<std::string, Problem>> first_order_problems() {
  std::vector<std::pair<std::string, Problem>> out;
  out.emplace_back("uniform_sta", shipped("uniform_sta"));
  out.emplace_back("sta", sta_problem());
  return out;
}

TEST_F(VectorEngine, RunsTheFirstOrderSuperTwistingLawsOnEulerAndImplicit) {
  for (const auto& [name, p] : first_order_problems()) {
    const ClosedLoop loop = make_closed_loop(p);
    ASSERT_EQ(loop.controllers[0]->kind(), name);
    ASSERT_EQ(loop.controllers[0]->augmented_dim(), 1) << name;
    EXPECT_EQ(loop.plant->lane_plant().kind, LanePlant::Kind::chain) << name;
    EXPECT_EQ(loop.controllers[0]->lane_law().kind, LaneLaw::Kind::super_twisting) << name;
    for (SimulationMethod m : kMethods) {
      SimOptions o = options(p, m, 1e-3, 1.0);
      ASSERT_TRUE(runs_on_vector_engine(loop, o)) << name << " " << method_name(m);
      EXPECT_FALSE(runs_on_vector_engine(loop, scalar(o))) << name;
      o.measured_loops = {0};
      EXPECT_TRUE(runs_on_vector_engine(loop, o)) << name << " measuring loop 0";
    }
    EXPECT_TRUE(runs_on_vector_engine(loop, options(p, SimulationMethod::sampled, 1e-3, 1.0))) << name;  // closed form
  }
}

TEST_F(VectorEngine, FirstOrderSuperTwistingAgreesWithTheScalarEngine) {
  for (const auto& [name, p] : first_order_problems()) {
    const ClosedLoop loop = make_closed_loop(p);
    const double h = 1e-4;
    for (SimulationMethod m : kMethods) {
      // Light: 5 s, so that sta from (0, 5) settles (at 3.60 s) under the sanitizers too.
      SimOptions o = options(p, m, h, testing::full_or_light(10.0, 5.0));
      o.record_trajectory = true;
      o.output_rate = 50.0;
      int settled = 0;
      for (const auto& ic : ics_of(p, testing::full_or_light(4, 1))) {
        const std::string what = name + " " + method_name(m) + " ic " + ::testing::PrintToString(ic);
        const auto [a, b] = both(loop, ic, o);
        // The chain plants' tolerances (ChainPlantsAgreeWithTheScalarEngine above, and why).
        const bool euler = m == SimulationMethod::euler;
        ASSERT_NO_FATAL_FAILURE(expect_engines_agree(a, b, h, euler ? 5e-6 : 1e-8, what, euler ? 1e-2 : 1e-3));
        // Settling counts z2 = v + F as well as e1: the same grid step on both engines.
        EXPECT_EQ(a.settling_time, b.settling_time) << what;
        settled += a.status == SimStatus::settled;
        EXPECT_LE(std::abs(a.sup_sigma_after_settling - b.sup_sigma_after_settling),
                  0.2 * std::max(a.sup_sigma_after_settling, b.sup_sigma_after_settling) + 1e-15)
            << what << " sup_sigma " << a.sup_sigma_after_settling << " vs " << b.sup_sigma_after_settling;
        EXPECT_LE(std::abs(a.disturbance_error_after_settling - b.disturbance_error_after_settling),
                  0.2 * std::max(a.disturbance_error_after_settling, b.disturbance_error_after_settling) + 1e-12)
            << what << " estimate error " << a.disturbance_error_after_settling << " vs "
            << b.disturbance_error_after_settling;
        ASSERT_TRUE(a.trajectory && b.trajectory) << what;
        const Trajectory &ta = *a.trajectory, &tb = *b.trajectory;
        ASSERT_EQ(ta.t.size(), tb.t.size()) << what;
        for (std::size_t k = 0; k < ta.t.size(); ++k) {
          EXPECT_LE(std::abs(ta.x[k][0] - tb.x[k][0]), 1e-5 * std::max(1.0, std::abs(tb.x[k][0])))
              << what << " x1 at t = " << ta.t[k];
          EXPECT_LE(std::abs(ta.disturbance_estimate[k][0] - tb.disturbance_estimate[k][0]),
                    1e-5 * std::max(1.0, std::abs(tb.disturbance_estimate[k][0])))
              << what << " -v at t = " << ta.t[k];
        }
      }
      EXPECT_GT(settled, 0) << name << " " << method_name(m) << ": the case needs runs that settle";
    }
  }
}

// The implicit step's set-valued region (controllers/implicit_super_twisting.hpp): once σ_k = e1
// is 0 and |w| ≤ h² λ2 μ1²/2, σ_{k+1} = 0 exactly and v_{k+1} = −F_k, so the applied input is
// −d(t_k) − σ_k/h, and the Euler step of x1' = u + d lands x1 on 0 up to the rounding of that one
// step (|σ| ~ 1e-21 here, docs/theory.md §11). While |σ_k/h| is below half an ulp of d the input
// is −d exactly and x1 stays where it landed. Where d crosses 1 (d = 1 + 0.5 sin 2t, at t = 3π/2
// within the window) its ulp halves, and a landing above h·ulp(d)/2 ≈ 5.5e-21 is no longer below
// it: the input rounds once more and x1 lands again, by at most h·ulp(d) (which value it lands on
// depends on the last ulps of the approach, so the two engines need not agree there). So on the
// lanes as on doubles, once on the set (0.1 s after settling: the approach inside ε takes finite
// time) every recorded e1 is at most 1e-18 and changes at most at those crossings, by at most
// h·2^-51 — no chattering, which a selection other than the exact 0 (a nonzero σ_{k+1},
// φ2 = ±μ1²/2) would cause at the scale h² λ2 ~ 1e-8 with a change at nearly every step — and the
// estimate −v_k = F_{k−1} + σ_{k−1}/h trails F_k = d(t_k) by at most h sup |d'| = h.
TEST_F(VectorEngine, FirstOrderSuperTwistingStaysExactlyOnTheSlidingSetOnLanes) {
  for (const auto& [name, p] : first_order_problems()) {
    const ClosedLoop loop = make_closed_loop(p);
    const double h = 1e-4;
    // sta from (0, 5) settles at 3.60 s, then needs 0.1 s + 50 samples on the set: 5 s at least.
    SimOptions o = options(p, SimulationMethod::implicit, h, testing::full_or_light(6.0, 5.0));
    o.record_trajectory = true;
    o.output_rate = 100.0;
    for (const std::vector<double>& ic : {std::vector<double>{0.0, 5.0}, std::vector<double>{-3.0, 2.0}}) {
      const std::string what = name + " ic " + ::testing::PrintToString(ic);
      const auto [a, b] = both(loop, ic, o);
      for (const SimResult* r : {&a, &b}) {
        const std::string which = what + (r == &a ? " lanes" : " scalar");
        ASSERT_EQ(r->status, SimStatus::settled) << which;
        const Trajectory& tr = *r->trajectory;
        int on_set = 0, landings = 0;
        double landed = 0.0;
        for (std::size_t k = 0; k < tr.t.size(); ++k) {
          if (tr.t[k] < *r->settling_time + 0.1) continue;  // the last approach inside ε
          if (on_set == 0) landed = tr.e[k][0];
          if (tr.e[k][0] != landed) {  // landed again (see above)
            ++landings;
            EXPECT_LE(std::abs(tr.e[k][0] - landed), h * 0x1p-51) << which << " e1 at t = " << tr.t[k];
            landed = tr.e[k][0];
          }
          EXPECT_LE(std::abs(landed), 1e-18) << which << " e1 at t = " << tr.t[k];
          EXPECT_EQ(tr.sigma[k][0], tr.e[k][0]) << which << " sigma at t = " << tr.t[k];
          EXPECT_LE(std::abs(tr.disturbance_estimate[k][0] - tr.disturbance[k][0]), 1.0001 * h + 1e-12)
              << which << " -v vs F at t = " << tr.t[k];
          EXPECT_NEAR(tr.disturbance[k][0], 1.0 + 0.5 * std::sin(2.0 * tr.t[k]), 1e-12) << which;
          ++on_set;
        }
        EXPECT_LE(landings, 2) << which << ": e1 may land again only where d crosses 1";
        EXPECT_GT(on_set, 50) << which << ": the run must spend time on the sliding set";
      }
    }
  }
}

TEST_F(VectorEngine, FirstOrderSuperTwistingBatchesGiveEveryJobItsLoneRunOnAnyThreadCount) {
  for (const auto& [name, p] : first_order_problems()) {
    const ClosedLoop loop = make_closed_loop(p);
    for (SimulationMethod m : kMethods) {
      // Light: fewer starts, not a shorter horizon (in 1 s no sta run settles).
      SimOptions o = options(p, m, 1e-3, 3.0);
      o.divergence_limit = 25.0;  // the starts of the wider box below beyond it end at once
      o.eps = 1e-2;  // z2 = v + F ≈ h |d'| ~ h = 1e-3 on the sliding set: ε = 1e-3 would not settle
      std::vector<BatchJob> jobs;
      for (const auto& ic : ics_of(p, testing::full_or_light(140, 30))) jobs.push_back({{3 * ic[0], 3 * ic[1]}, nullptr});
      for (int threads : {1, 2}) {
        const BatchSummary s = simulate_batch(loop, jobs, o, threads);
        int ended_early = 0, settled = 0;
        for (std::size_t i = 0; i < jobs.size(); ++i) {
          const SimResult lone = simulate(loop, jobs[i].e0, o);
          EXPECT_EQ(s.results[i].engine, SimEngine::vector_lanes) << i;
          EXPECT_EQ(lone.engine, SimEngine::vector_lanes) << i;
          ended_early += lone.status == SimStatus::diverged;
          settled += lone.status == SimStatus::settled;
          testing::expect_same_results(s.results[i], lone, name + " " + method_name(m) + " " + std::to_string(i));
        }
        EXPECT_GT(ended_early, 0) << name << ": the case needs lanes that end early";
        EXPECT_GT(settled, 0) << name << ": the case needs lanes that settle";
      }
    }
  }
}

// ---- `sampled` on the lanes (docs/theory.md §11, run_sampled's steps): the controller every Ts
// on the encoder-quantised e, its output saturated and held, RK4 between the samples in substeps
// of at most `step`. The same operations as the scalar engine (SimEngine::sampled) but the vector
// sin/cos, ∛ and pow; a quantised e_1 can round the other way only where e_1/q is within an ulp
// of a half-integer (none here). Cases: the arm, the car, the helicopter (both loops quantised
// and saturated), chains from expressions (mass_spring_friction; pendulum_chain with d(t, x),
// compiled with f; chain3, double_integrator and the first-order uniform_sta chain, whose x_n'
// depends on t only: the closed form between samples) and state_space plants (internal4,
// pendulum_motor).
std::vector<std::pair<std::string, Problem>> sampled_problems() {
  std::vector<std::pair<std::string, Problem>> out;
  out.reserve(10);  // no growth from an empty vector: GCC 12 warns falsely (-Warray-bounds)
  for (const std::string name : {"robot_arm", "car", "helicopter", "mass_spring_friction", "pendulum_motor",
                                  "chain3", "double_integrator", "uniform_sta"})
    out.emplace_back(name, shipped(name));
  out.emplace_back("pendulum_chain", pendulum_chain());
  out.emplace_back("internal4", internal_dynamics_4());
  return out;
}

SimOptions sampled_options(const Problem& p, double Ts, double step, double horizon, std::size_t nloops) {
  SimOptions o = options(p, SimulationMethod::sampled, step, horizon);
  o.settings.sample_period = Ts;
  o.settings.encoder_counts.assign(nloops, 65536.0);  // q = 2π/65536 ≈ 9.6e-5 < ε
  return o;
}

TEST_F(VectorEngine, SampledAgreesWithTheScalarEngineWithQuantisationAndSaturation) {
  // (Ts, step): step divides Ts (metrics every step, one RK4 substep each), and not (metrics at
  // the samples only, 3 RK4 substeps per sample, the first from the point's x').
  const std::pair<double, double> grids[] = {{1e-3, 2.5e-4}, {1e-3, 4e-4}};
  for (const auto& [name, p] : sampled_problems()) {
    const ClosedLoop loop = make_closed_loop(p);
    const std::size_t nloops = loop.controllers.size();
    for (const auto& [Ts, step] : grids) {
      SimOptions o = sampled_options(p, Ts, step, testing::full_or_light(6.0, 1.5), nloops);
      const double h = step < Ts && std::abs(Ts / step - std::round(Ts / step)) < 1e-9 ? step : Ts;
      for (const auto& ic : ics_of(p, testing::full_or_light(2, 0))) {
        const std::string what = name + " Ts " + std::to_string(Ts) + " step " + std::to_string(step) +
                                 " ic " + ::testing::PrintToString(ic);
        // Saturation active: every input limited to 0.7 of the unsaturated peak, which the
        // saturated runs then reach exactly.
        o.settings.u_limit.clear();
        const double peak = simulate(loop, ic, scalar(o)).peak_u;
        ASSERT_GT(peak, 0.0) << what;
        o.settings.u_limit.assign(static_cast<std::size_t>(loop.plant->input_dim()), 0.7 * peak);
        o.record_trajectory = true;
        o.output_rate = 50.0;
        const SimResult a = simulate(loop, ic, o), b = simulate(loop, ic, scalar(o));
        ASSERT_EQ(a.engine, SimEngine::vector_lanes) << what;
        ASSERT_EQ(b.engine, SimEngine::sampled) << what;
        EXPECT_EQ(b.peak_u, 0.7 * peak) << what << ": saturation must be active";
        // mass_spring_friction (λ2 = 125) chatters at Ts = 1e-3 with a band of ~1e-4 in x2, and
        // from the first ulp-sized flip its two runs chatter apart (the file comment): the
        // settling time within 5 Ts (observed ≤ 2 Ts), ∫u², ITAE to 5e-5 (observed ≤ 1.5e-5), TV
        // to 2e-2 (observed ≤ 6.5e-3), the states to 5e-4 (observed ≤ 9.5e-5). Every other case
        // within the smooth tolerances (peak |u| is the saturation limit on both).
        const bool chatters = name == "mass_spring_friction";
        if (chatters) {
          ASSERT_EQ(a.status, b.status) << what;
          ASSERT_EQ(a.settling_time.has_value(), b.settling_time.has_value()) << what;
          if (a.settling_time) {
            EXPECT_LE(std::abs(*a.settling_time - *b.settling_time), 5.0001 * Ts) << what;
          }
          expect_rel(a.peak_u, b.peak_u, 1e-8, what + " peak_u");
          expect_rel(a.integral_u2, b.integral_u2, 5e-5, what + " integral_u2");
          expect_rel(a.itae, b.itae, 5e-5, what + " itae");
          expect_rel(a.total_variation, b.total_variation, 2e-2, what + " total_variation");
        } else {
          ASSERT_NO_FATAL_FAILURE(expect_engines_agree(a, b, h, 1e-8, what));
        }
        ASSERT_TRUE(a.trajectory && b.trajectory) << what;
        const Trajectory &ta = *a.trajectory, &tb = *b.trajectory;
        ASSERT_EQ(ta.t.size(), tb.t.size()) << what;
        const double x_tol = chatters ? 5e-4 : 1e-5;
        for (std::size_t k = 0; k < ta.t.size(); ++k)
          for (std::size_t j = 0; j < ta.x[k].size(); ++j)
            EXPECT_LE(std::abs(ta.x[k][j] - tb.x[k][j]), x_tol * std::max(1.0, std::abs(tb.x[k][j])))
                << what << " x" << j + 1 << " at t = " << ta.t[k];
      }
    }
  }
}

// The quantisation is applied on the lanes: the helicopter with coarse encoders (2π/512) runs
// differently from the unquantised loop, on both engines alike.
TEST_F(VectorEngine, SampledQuantisesEachLoopsAngleOnTheLanes) {
  const Problem p = shipped("helicopter");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sampled_options(p, 1e-3, 2.5e-4, testing::full_or_light(4.0, 1.0), 2);
  const std::vector<double> ic = p.scenario.ics.front();
  const SimResult fine = simulate(loop, ic, o);
  for (const std::vector<double>& counts : {std::vector<double>{512.0, 0.0}, std::vector<double>{0.0, 512.0}}) {
    o.settings.encoder_counts = counts;
    const SimResult a = simulate(loop, ic, o), b = simulate(loop, ic, scalar(o));
    ASSERT_EQ(a.engine, SimEngine::vector_lanes);
    ASSERT_EQ(b.engine, SimEngine::sampled);
    EXPECT_GT(std::abs(a.itae - fine.itae), 1e-6 * fine.itae) << "the encoder must change the run";
    ASSERT_NO_FATAL_FAILURE(expect_engines_agree(a, b, 2.5e-4, 1e-8, ::testing::PrintToString(counts)));
  }
}

TEST_F(VectorEngine, SampledBatchesGiveEveryJobItsLoneRunOnAnyThreadCount) {
  // As ABatchOfAnySizeGivesEveryJobItsLoneRun: 143 jobs, some beyond the divergence limit at the
  // start, some later in their x2 transient (compaction mid-run; in the light horizon of 0.3 s too).
  const Problem p = shipped("robot_arm");
  const ClosedLoop loop = make_closed_loop(p);
  SimOptions o = sampled_options(p, 1e-3, 2.5e-4, testing::full_or_light(2.0, 0.3), 1);
  o.divergence_limit = 90.0;
  o.settings.u_limit = {40.0};
  expect_batches_give_lone_runs(p, loop, o, "sampled");
}

TEST_F(VectorEngine, SampledDivergenceAndWorkLimitEndRunsAsOnTheScalarEngine) {
  const Problem nan_d = shipped_with_d("robot_arm", "t > 0.5 ? sqrt(-1) : 2");
  const Problem arm = shipped("robot_arm");
  struct Case {
    const Problem* p;
    std::vector<double> ic;
    double limit;
    long long max_steps;
    SimStatus status;
  };
  const Case cases[] = {
      {&nan_d, {0.5, 0.0}, 1e6, 100000000, SimStatus::diverged},  // NaN from d(t > 0.5) in RK4
      {&arm, {-100.0, -30.0}, 99.0, 100000000, SimStatus::diverged},  // beyond the limit at t = 0
      {&arm, {-100.0, -30.0}, 1e6, 700, SimStatus::work_limit},
  };
  for (const Case& c : cases) {
    const ClosedLoop loop = make_closed_loop(*c.p);
    SimOptions o = sampled_options(*c.p, 1e-3, 2.5e-4, 1.0, 1);
    o.divergence_limit = c.limit;
    o.settings.max_steps = c.max_steps;
    const SimResult a = simulate(loop, c.ic, o), b = simulate(loop, c.ic, scalar(o));
    const std::string what = c.p->disturbance.d + " limit " + std::to_string(c.limit);
    EXPECT_EQ(a.engine, SimEngine::vector_lanes) << what;
    EXPECT_EQ(b.engine, SimEngine::sampled) << what;
    EXPECT_EQ(b.status, c.status) << what << ": " << b.message;
    EXPECT_EQ(a.status, b.status) << what;
    EXPECT_EQ(a.steps, b.steps) << what;
    EXPECT_EQ(a.t_end, b.t_end) << what;
    EXPECT_EQ(a.message, b.message) << what;
    expect_rel(a.itae, b.itae, 1e-8, what + " itae");
  }
}

// The comparison laws under `sampled` on lanes against the scalar engine, from the problem's
// starts and its box corner, within comparison_tolerance (the same reasoning: the held input
// changes the chattering's period, not which signs are decided at an ulp).
TEST_F(VectorEngine, SampledComparisonLawsAgreeWithTheScalarEngine) {
  for (const ComparisonCase& c : comparison_cases()) {
    const Problem p = with_law(c);
    const ClosedLoop loop = make_closed_loop(p);
    const ComparisonTolerance tol = comparison_tolerance(c);
    SimOptions o = sampled_options(p, 1e-3, 2.5e-4, testing::full_or_light(3.0, 1.0), loop.controllers.size());
    if (tol.eps > 0) o.eps = tol.eps;
    for (const auto& ic : ics_of(p, 0)) {
      const std::string what = c.law + " on " + c.plant + " sampled ic " + ::testing::PrintToString(ic);
      const SimResult a = simulate(loop, ic, o), b = simulate(loop, ic, scalar(o));
      ASSERT_EQ(a.engine, SimEngine::vector_lanes) << what;
      ASSERT_EQ(b.engine, SimEngine::sampled) << what;
      ASSERT_EQ(a.status, b.status) << what;
      EXPECT_EQ(a.steps, b.steps) << what;
      ASSERT_EQ(a.settling_time.has_value(), b.settling_time.has_value()) << what;
      if (a.settling_time) {
        EXPECT_LE(std::abs(*a.settling_time - *b.settling_time), 1.0001 * 2.5e-4) << what;
      }
      expect_rel(a.peak_u, b.peak_u, tol.peak_u, what + " peak_u");
      expect_rel(a.integral_u2, b.integral_u2, tol.u2 < 0 ? tol.smooth : tol.u2, what + " integral_u2");
      expect_rel(a.itae, b.itae, tol.smooth, what + " itae");
      expect_rel(a.total_variation, b.total_variation, tol.tv, what + " total_variation");
    }
  }
}

}  // namespace
}  // namespace uchosma
