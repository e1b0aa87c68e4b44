#pragma once
// Whether the internal dynamics stayed bounded over the scenario (docs/new-plant.md §7). A plant
// whose chain coordinates do not fix its whole state (Plant::internal_dynamics_dim > 0: a
// state_space plant of relative degree r < N) has directions no loop controls; Theorem 1 speaks of
// the chain only. Every run of the worst-case search tracks sup |x_j| of each physical state
// before and in the last quarter of the horizon (SimResult::state_bounds), and the verdict is
//   diverged  some run left the divergence limit or became non-finite;
//   growing   some run's last-quarter sup of a state exceeds 1.01 × its sup before + 1e-9
//             (StateBounds::growing_state): still growing at the end of the horizon;
//   bounded   neither. A finite simulation cannot prove boundedness for all time: "bounded"
//             means over the simulated horizon and not growing at its end.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/problem/problem.hpp"
#include "uchosma/sim/result.hpp"

namespace uchosma::verifier {

enum class InternalVerdict { bounded, growing, diverged };
std::string_view to_string(InternalVerdict v);

struct InternalDynamics {
  int dim = 0;                      ///< Plant::internal_dynamics_dim
  std::vector<std::string> states;  ///< names of the physical state's entries
  std::vector<double> sup;          ///< per state: sup |x_j| over every run
  std::vector<double> sup_late;     ///< per state: sup over every run's last quarter
  double late_from = 0.0;           ///< where the last quarter starts [s]
  int runs = 0;                     ///< runs that tracked their bounds
  int diverged = 0;                 ///< of them, ended `diverged`
  int growing_runs = 0;             ///< of them, still growing at the end
  /// The first growing run (in grid, explicit ics, adversarial order): the state, the run's
  /// initial condition and part, and its sups before and in the last quarter.
  struct Growth {
    int state = 0;
    std::vector<double> ic;
    std::string source;
    double early = 0.0, late = 0.0;
  };
  std::optional<Growth> growth;
  InternalVerdict verdict = InternalVerdict::bounded;
  /// One sentence for the summary, the report and the warnings.
  std::string describe() const;
};

/// The runs' StateBounds summed up (run i from ics[i], part sources[i]); empty when the plant has
/// no internal dynamics or no run tracked its bounds.
std::optional<InternalDynamics> internal_dynamics(const Problem& problem, const std::vector<const SimResult*>& runs,
                                                  const std::vector<const std::vector<double>*>& ics,
                                                  const std::vector<const char*>& sources);

/// report.json's internal_dynamics (README.md).
nlohmann::json to_json(const InternalDynamics& d);

}  // namespace uchosma::verifier
