// Problems built in code (problem.hpp): the helpers and complete_problem().
#include <cmath>
#include <string>

#include "uchosma/problem/problem.hpp"
#include "uchosma/problem/problem_file.hpp"

namespace uchosma {

PlantSpec chain_plant(int order, std::string f, std::string g) {
  PlantSpec spec;
  spec.kind = "chain";
  spec.params["order"] = static_cast<double>(order);
  spec.params["f"] = std::move(f);
  spec.params["g"] = std::move(g);
  return spec;
}

ControllerSpec uchosma_controller(double alpha, std::vector<double> k, std::vector<double> eta,
                                  std::vector<double> lambda, std::vector<double> mu, double delta0) {
  ControllerSpec spec;
  spec.kind = "uchosma";
  spec.params["alpha"] = {alpha};
  spec.params["k"] = std::move(k);
  spec.params["eta"] = std::move(eta);
  spec.params["lambda"] = std::move(lambda);
  spec.params["mu"] = std::move(mu);
  spec.params["delta0"] = {delta0};
  return spec;
}

void complete_problem(Problem& p) {
  auto fail = [&](const std::string& key, const std::string& reason) {
    throw ProblemError(p.file, 0, 0, key, reason);
  };
  auto positive = [&](const std::string& key, double v) {
    if (!(v > 0) || !std::isfinite(v)) fail(key, "must be a finite number > 0, got " + std::to_string(v));
  };
  if (p.name.empty()) fail("name", "must not be empty");
  if (!p.plant) {
    p.plant_spec.disturbance = p.disturbance.d;
    try {
      p.plant = make_plant(p.plant_spec);
    } catch (const PlantSpecError& e) {
      fail(e.section() + (e.key().empty() ? "" : "." + e.key()), e.what());
    } catch (const std::exception& e) {
      fail("plant", std::string("cannot build plant '") + p.plant_spec.kind + "': " + e.what());
    }
    if (!p.plant) fail("plant.kind", "the plant registry returned no plant");
  }
  if (!(p.disturbance.Delta >= 0) || !std::isfinite(p.disturbance.Delta))
    fail("disturbance.Delta", "must be a finite number >= 0");

  const auto loops = p.plant->loops();
  if (p.controllers.size() != loops.size())
    fail("controller", "expected one controller per plant loop (" + std::to_string(loops.size()) + "), got " +
                           std::to_string(p.controllers.size()));
  // An initial condition has the chain coordinates of every loop and the law's own states (e.g.
  // z2 of a first-order super-twisting loop), as in a problem file (problems/README.md).
  // A state_space plant's initial conditions are its physical state instead of the chains.
  std::size_t dim = p.plant->physical_initial_conditions() ? static_cast<std::size_t>(p.plant->state_dim()) : 0;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const std::string key = loops.size() == 1 ? "controller" : "controller." + loops[l].name;
    try {
      const auto law = make_controller(p.controllers[l], loops[l].order);
      dim += static_cast<std::size_t>((p.plant->physical_initial_conditions() ? 0 : loops[l].order) + law->augmented_dim());
    } catch (const ControllerSpecError& e) {
      fail(key + (e.key().empty() ? "" : "." + e.key()), e.what());
    } catch (const std::exception& e) {
      fail(key, e.what());
    }
  }
  if (p.file_controllers.empty()) p.file_controllers = p.controllers;

  ScenarioSettings& s = p.scenario;
  if (!s.ic_box.empty() && s.ic_box.size() != dim)
    fail("scenario.ic_box", "expected " + std::to_string(dim) + " rows [lo, hi], got " + std::to_string(s.ic_box.size()));
  for (const auto& [lo, hi] : s.ic_box)
    if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) fail("scenario.ic_box", "every row needs lo <= hi, finite");
  if (s.grid.size() != s.ic_box.size())
    fail("scenario.grid", "expected " + std::to_string(s.ic_box.size()) + " point counts (one per ic_box row), got " +
                              std::to_string(s.grid.size()));
  for (int g : s.grid)
    if (g < 1) fail("scenario.grid", "every count must be >= 1");
  for (const auto& ic : s.ics)
    if (ic.size() != dim) fail("scenario.ics", "every initial condition needs " + std::to_string(dim) + " coordinates");
  positive("scenario.horizon", s.horizon);
  positive("scenario.eps", s.eps);
  positive("simulation.step", p.simulation.step);
  if (!(s.divergence_limit > s.eps)) fail("scenario.divergence_limit", "must be larger than eps");
  if (!(p.simulation.step < s.horizon)) fail("simulation.step", "must be smaller than the horizon");
  if (!p.tuning.free.empty()) p.tuning.present = true;
}

}  // namespace uchosma
