#pragma once
// The report's plots: the data each one shows (also written beside the report as .dat, so users
// can replot it and tests can count it) and the gnuplot script that draws it as SVG.
#include <string>
#include <vector>

#include "uchosma/problem/problem.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verifier::report {

struct Plot {
  std::string name;       ///< file stem: NAME.svg, NAME.dat
  std::string data;       ///< content of NAME.dat
  std::string script;     ///< gnuplot script reading NAME.dat, writing NAME.svg
  std::string caption;
  std::string svg;        ///< filled by render()
};

/// Display names of the chain coordinates: e1..en for one loop, LOOP_e1.. for several.
std::vector<std::string> coordinate_names(const Problem& problem, std::size_t n);

/// Settling-time maps over the IC grid: the full grid for n = 2 (one axis for n = 1), 2-D slices
/// through the grid cell nearest to the worst case for n > 2 (every pair of coordinates up to 10
/// slices, else consecutive pairs). Empty when there is no grid. `why_none` says why.
std::vector<Plot> heatmap_plots(const WorstCase& wc, const std::vector<std::string>& names,
                                std::string* why_none);

/// T(R) of the uniformity study: each direction, the worst over directions, unsettled radii
/// marked at the horizon, Lemma 1's T_max of each loop as a horizontal line, the fitted laws; with
/// a comparison, also the worst T(R) of every row that has a study of its own (one figure, log R).
Plot uniformity_plot(const UniformityStudy& u, const std::vector<std::pair<std::string, double>>& tmax,
                     double horizon, const Comparison* comparison = nullptr);

/// The worst case's recorded trajectory: chain coordinates, control, and max_i |e_i| on a log
/// axis against ε with the settling time marked. Empty name when nothing was recorded.
Plot trajectory_plot(const WorstCase& wc, const std::vector<std::string>& names, double eps);

/// The comparison's figure (like the paper's Figs. 1–3): every chain coordinate and every
/// actuator input of each compared controller from Comparison::figure_ic, one panel per signal,
/// one line per row. Empty name when no row recorded a trajectory.
Plot comparison_plot(const Comparison& c, const std::vector<std::string>& names);

/// Runs gnuplot on the plot and stores the SVG in plot.svg.
void render(Plot& plot);

}  // namespace uchosma::verifier::report
