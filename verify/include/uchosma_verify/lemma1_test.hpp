#pragma once
// Testing Lemma 1's claimed bound on the (σ, Ξ) subsystem (paper eqs. 5, 16d–16e;
// docs/theory.md §7, §9.3):
//   σ' = −λ1 φ1(σ) + Ξ,    Ξ' = −λ2 φ2(σ) + δ(t),    |δ| ≤ Δ,
// whose convergence time the paper bounds by T_max = (6/λ2)(λ2/λ1)^4 + (2/λ1)(λ1/λ2)^{3/4}.
// That bound ignores μ1, μ2 and does not scale like a time under the exact symmetry
// (λ1, λ2, Δ) → (cλ1, c²λ2, c²Δ), (σ0, Ξ0) → (σ0, cΞ0), t → t/c, so it is tested, never assumed:
// simulated from initial states over many orders of magnitude under several worst-case
// perturbations, then maximised by a batch pattern search over direction and log-radius
// (verify/src/pattern_search.hpp) from the grid's slowest points.
//
// Simulation: implicit (backward Euler in σ) steps of the σ-subsystem model
// (uchosma/sim/sigma_subsystem.hpp, run on SIMD lanes where the CPU has them), which reach
// (σ, Ξ) = (0, 0) exactly and stay there while |δ| ≤ λ2 μ1²/2. The convergence time of a run is the
// first time the state is exactly at the origin, confirmed by a dwell (the state must stay there
// for `dwell` seconds); a run that does not converge within the horizon counts as the horizon.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "uchosma/controllers/super_twisting_law.hpp"
#include "uchosma/sim/sigma_subsystem.hpp"

namespace uchosma::verifier {

/// What Lemma 1's test found on one loop.
enum class Lemma1Verdict {
  violated,        ///< a convergence time beyond T_max by more than the time resolution
  holds_in_tests,  ///< every run converged within T_max (evidence, not a proof)
};
/// "violated", "holds_in_tests": the words of report.json and the terminal.
std::string_view to_string(Lemma1Verdict v);

/// The perturbation δ(t) of a run, a function of the current state (uchosma/sim/sigma_subsystem.hpp).
using Perturbation = SigmaPerturbation;
std::string_view to_string(Perturbation p);
const std::vector<Perturbation>& all_perturbations();

struct SigmaRunOptions {
  double Delta = 0.0;
  double step = 0.0;     ///< 0 = automatic (see lemma1_time_scales)
  double horizon = 0.0;  ///< 0 = automatic
  double dwell = 0.0;    ///< 0 = automatic
};

struct SigmaRun {
  std::array<double, 2> z0{};
  Perturbation perturbation = Perturbation::zero;
  bool converged = false;
  double time = 0.0;      ///< convergence time, or the horizon when not converged
  long long steps = 0;
};

/// Step, horizon and dwell chosen from the gains when the options leave them 0:
/// h = clamp(min(T_max, 1/λ1)/500, 1e-6, 1e-3), horizon = max(20 T_max, 10 s),
/// dwell = max(0.02 horizon, 100 h). Returns the completed options.
SigmaRunOptions lemma1_time_scales(const SuperTwistingGains& g, SigmaRunOptions opt);

/// One run of the σ-subsystem from z0 under perturbation p.
SigmaRun simulate_sigma_subsystem(const SuperTwistingGains& g, std::array<double, 2> z0,
                                  Perturbation p, const SigmaRunOptions& opt);

/// Runs from every z0 under p, as simulate_sigma_subsystem on each (the same runs to the bit), in
/// one batch: on SIMD lanes when `vector` and the CPU has them. *engine (if not null) says
/// which path ran.
std::vector<SigmaRun> simulate_sigma_subsystem_batch(const SuperTwistingGains& g,
                                                     const std::vector<std::array<double, 2>>& z0,
                                                     Perturbation p, const SigmaRunOptions& opt,
                                                     bool vector = true, SigmaEngine* engine = nullptr);

struct Lemma1Options {
  double Delta = 0.0;
  SigmaRunOptions run;                    ///< step/horizon/dwell (0 = automatic)
  std::vector<double> radii;              ///< empty = 10^-3 … 10^8, one per decade
  int directions = 8;                     ///< directions on the circle per radius
  int search_evaluations = 200;           ///< search budget per perturbation (0 = no search)
  int search_starts = 4;                  ///< pattern-search starts per perturbation (the slowest grid points)
  std::uint64_t seed = 1;                 ///< seed of the pattern search's random points
  int threads = 0;                        ///< worker threads (0 = all cores); same result for any
  /// c of the time-scaling check; a power of two makes the check exact in floating point too.
  double scaling_factor = 2.0;
};

struct ScalingCheck {
  double c = 2.0;
  std::array<double, 2> z0{};
  double time = 0.0;          ///< T at the problem's gains
  double time_scaled = 0.0;   ///< T at (cλ1, c²λ2, c²Δ) from (σ0, cΞ0)
  double relative_error = 0.0;  ///< |time_scaled − time/c| / (time/c)
  double tmax = 0.0, tmax_scaled = 0.0;  ///< T_max at both gain sets (a time would scale by 1/c)
};

struct Lemma1Result {
  Lemma1Verdict verdict = Lemma1Verdict::holds_in_tests;
  double tmax = 0.0;
  double max_time = 0.0;        ///< largest convergence time found
  SigmaRun witness;             ///< the run that produced it
  int grid_runs = 0;            ///< runs of the radius × direction × perturbation scan
  int search_runs = 0;          ///< runs spent by the pattern search
  int not_converged = 0;        ///< runs that did not converge within the horizon
  SigmaRunOptions run;          ///< the step/horizon/dwell used
  ScalingCheck scaling;
  std::string tried;            ///< what was tried, one line
  SigmaEngine engine = SigmaEngine::scalar;  ///< the path that ran the runs (lanes or doubles)
  int lane_width = 1;           ///< runs per instruction on that path
};

/// Tests Lemma 1 for super-twisting gains g (μ1 > 0) and perturbation bound Δ.
Lemma1Result test_lemma1(const SuperTwistingGains& g, const Lemma1Options& opt);

}  // namespace uchosma::verifier
