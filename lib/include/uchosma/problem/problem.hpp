#pragma once
// A problem: plant, disturbance, controller(s), scenario, simulation and tuning settings. Two
// producers: a problem file (problems/README.md documents the schema; problem_file.hpp reads it)
// and code (README.md "Library": fill the fields, whose defaults are the file's, then call
// complete_problem()).
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "uchosma/controllers/registry.hpp"
#include "uchosma/plants/registry.hpp"

namespace uchosma {

/// Bad input: a problem or gains file that cannot be used. what() is
/// "FILE:LINE:COL: KEY: REASON" (line/column omitted when unknown; file too, for a problem
/// built in code).
class ProblemError : public std::runtime_error {
 public:
  ProblemError(std::filesystem::path file, int line, int column, std::string key,
               std::string reason);
  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::filesystem::path file_;
  int line_, column_;
  std::string key_, reason_;
};

struct DisturbanceSettings {
  std::string d = "0";            ///< matched disturbance d(t, x) (expression)
  double Delta = 0.0;             ///< declared bound on |d/dt (f + g d)| (Assumption 2)
  /// `Delta = "estimate"`: Delta is the sup of |dF/dt| observed over the scenario's runs times
  /// Delta_margin, which uchosma-verify and uchosma-tune find before they use it (0 until then).
  bool Delta_estimate = false;
  double Delta_margin = 1.5;      ///< > 1; only with Delta_estimate
  /// `Delta_box` (problems/README.md): [lo, hi] per physical state, over which, for t in
  /// [0, horizon] and |u| ≤ Delta_u_max, the tools bound |dF/dt| by interval arithmetic
  /// (lumped_rate_box_bound); empty = no box.
  std::vector<std::pair<double, double>> Delta_box = {};
  double Delta_u_max = 0.0;       ///< the box's input bound (default: tuning.u_max)
  /// `Delta = "bound"`: Delta is that bound, computed when the file is read.
  bool Delta_bound = false;
};

struct ScenarioSettings {
  std::vector<std::pair<double, double>> ic_box;  ///< per chain coordinate [lo, hi]; may be empty
  std::vector<int> grid;                           ///< points per coordinate over ic_box
  std::vector<std::vector<double>> ics;            ///< explicit initial conditions (chain coords)
  double horizon = 20.0;                           ///< T_end [s]
  double eps = 1e-3;                               ///< settling ball radius ε
  double divergence_limit = 1e12;                  ///< |x| above this: diverged
  /// How long a run must stay in the ε-ball before T_end to count as settled [s]; empty = the
  /// default of SimOptions::effective_dwell (5 % of the horizon, at least 100 steps).
  std::optional<double> dwell;
  /// Loops the metrics measure (empty = every loop): t_s and ITAE over their chain coordinates,
  /// peak |u|, ∫u² and total variation over their actuator inputs (one input per loop, in loop
  /// order). For tuning or verifying one loop of a multi-loop plant, e.g. ["pitch"].
  std::vector<std::string> measured_loops;

  /// Grid points over ic_box (row-major, last coordinate fastest) followed by `ics`.
  std::vector<std::vector<double>> initial_conditions() const;
};

enum class SimulationMethod { euler, implicit, sampled };
/// How `sampled` integrates a plant between samples when it cannot propagate it in closed form
/// (docs/theory.md §11): classical Runge–Kutta with substeps of at most `step`, or SUNDIALS CVODE
/// (adaptive, restarted at every sample: an independent check, 5–14× the cost).
enum class PlantIntegrator { rk4, cvode };

struct SimulationSettings {
  SimulationMethod method = SimulationMethod::implicit;
  double step = 1e-4;                 ///< fixed step h [s]
  double sample_period = 2.5e-4;      ///< controller period Ts for `sampled` [s]
  PlantIntegrator plant_integrator = PlantIntegrator::rk4;  ///< `sampled` between samples
  std::vector<double> encoder_counts; ///< counts per revolution per loop (0 = no quantisation)
  std::vector<double> u_limit;        ///< actuator saturation per input (0 = none)
  long long max_steps = 200000000;    ///< work limit per trajectory
  bool operator==(const SimulationSettings&) const = default;
};

struct TuningSettings {
  bool present = false;               ///< the file has a [tuning] section
  std::vector<std::string> free;      ///< e.g. {"k", "eta", "alpha", "lambda"}
  double u_max = 0.0;                 ///< 0 = no actuator constraint
  double hurwitz_margin = 0.0;
  std::map<std::string, std::pair<double, double>> bounds;
  std::optional<double> max_total_variation;
};

/// One controller of a comparison run: a `[compare.LABEL]` table of the problem file,
/// read exactly like `[controller]`, or a registry example named by kind.
struct ComparisonEntry {
  std::string label;                        ///< the table's LABEL (or the kind, for an example)
  std::vector<ControllerSpec> controllers;  ///< one per plant loop
  bool example_gains = false;               ///< the registry's example gains for the loop order(s)
};

/// The `[compare]` section (problems/README.md).
struct CompareSettings {
  bool present = false;                  ///< the file has a [compare] section
  std::vector<ComparisonEntry> tables;   ///< every [compare.LABEL], in file order
  /// What a comparison runs by default: the `kinds` list resolved (labels or kinds, in its
  /// order), else every table in file order.
  std::vector<ComparisonEntry> entries;
};

struct Problem {
  std::string name;
  std::filesystem::path file;                  ///< where it was read from ("" if built in code)
  PlantSpec plant_spec;
  std::shared_ptr<const Plant> plant;          ///< built from plant_spec
  std::vector<ControllerSpec> controllers;     ///< one per plant loop
  /// [controller] as read from the file; `controllers` may be replaced later (a gains file), and
  /// a comparison then shows both ("uchosma (problem)" and "tuned").
  std::vector<ControllerSpec> file_controllers;
  CompareSettings compare;
  DisturbanceSettings disturbance;
  ScenarioSettings scenario;
  SimulationSettings simulation;
  TuningSettings tuning;
};

/// A chain of integrators of order n, x_n' = f + g (u + d) (lib/src/plants/KEYS.md "chain"):
/// f and g are expressions in t and x1..xn.
PlantSpec chain_plant(int order, std::string f = "0", std::string g = "1");

/// UCHOSMA's law of eq. (9) (variant "theorem", corrected φ2) for a loop of order n = k.size():
/// α = α_n (the α_i follow eq. (13)), gains k, η, the super-twisting λ = (λ1, λ2) and μ = (μ1,
/// μ2), and Δ0 (problems/README.md, [controller]).
ControllerSpec uchosma_controller(double alpha, std::vector<double> k, std::vector<double> eta,
                                  std::vector<double> lambda, std::vector<double> mu = {1.0, 1.0},
                                  double delta0 = 1.0);

/// Completes a problem built in code, and checks what the types alone cannot: builds `plant` from
/// `plant_spec` (with `disturbance.d` as its disturbance) when it is not set; one controller per
/// plant loop, each one a law the registry builds for its loop's order; `file_controllers` set to
/// `controllers` when empty; scenario lengths (ic_box rows, grid, ics) equal to the number of
/// coordinates of an initial condition (chain coordinates plus the laws' own states); positive
/// horizon, ε and step; `tuning.present`
/// when `tuning.free` is given. Throws ProblemError naming the key as a problem file would
/// ("scenario.ic_box", "controller.k", …); file, line and column are those of `file` or empty.
/// load_problem's problems pass it unchanged.
void complete_problem(Problem& problem);

}  // namespace uchosma
