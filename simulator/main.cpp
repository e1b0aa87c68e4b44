// uchosma-sim: simulates a problem's closed loop from one initial condition (or the problem's
// `ics` list) and writes the trajectory (CSV), plots (gnuplot: states, control, σ, disturbance
// against its estimate, like the paper's Figs. 1–3 and 6–7) and the metrics (JSON).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "uchosma/cli/input_error.hpp"
#include "uchosma/cli/parse_command_line.hpp"
#include "uchosma/cli/program.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/plants/registry.hpp"
#include "uchosma/problem/comparison.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/report/atomic_file.hpp"
#include "uchosma/report/gnuplot.hpp"
#include "uchosma/sim/simulate.hpp"

namespace {

using namespace uchosma;
namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // the environment failed (gnuplot, file system)
constexpr int kExitBadInput = 2;

/// Bad command-line input that is not a problem-file error.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  std::string problem, gains, ic, csv, plot, json, method, controller;
  double horizon = 0.0, step = 0.0, rate = 1000.0;
  int threads = 0;
  bool quiet = false;
};

std::vector<double> parse_ic(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t pos = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &pos);
    } catch (const std::exception&) {
      throw BadInput("--ic: '" + item + "' is not a number");
    }
    if (item.find_first_not_of(" \t", pos) != std::string::npos || !std::isfinite(x))
      throw BadInput("--ic: '" + item + "' is not a finite number");
    v.push_back(x);
  }
  if (v.empty()) throw BadInput("--ic: empty list");
  return v;
}

nlohmann::json to_json(const SimResult& r) {
  nlohmann::json j;
  j["status"] = std::string(to_string(r.status));
  j["settling_time"] = r.settling_time ? nlohmann::json(*r.settling_time) : nlohmann::json(nullptr);
  j["entered_at"] = r.entered_at ? nlohmann::json(*r.entered_at) : nlohmann::json(nullptr);
  j["peak_u"] = r.peak_u;
  j["total_variation"] = r.total_variation;
  j["integral_u2"] = r.integral_u2;
  j["itae"] = r.itae;
  j["steps"] = r.steps;
  return j;
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.10g}", v);
}

struct Columns {
  std::vector<std::string> e, x, u, loops;
};

Columns column_names(const Plant& plant) {
  Columns c;
  for (const LoopInfo& l : plant.loops()) {
    c.loops.push_back(l.name);
    for (int i = 1; i <= l.order; ++i)
      c.e.push_back(plant.loops().size() > 1 ? fmt::format("{}_e{}", l.name, i) : fmt::format("e{}", i));
  }
  c.x = plant.state_names();  // x1..xn, or a state_space plant's `states`
  for (int j = 1; j <= plant.input_dim(); ++j) c.u.push_back(fmt::format("u{}", j));
  return c;
}

std::string csv_text(const Columns& c, const std::vector<SimResult>& runs) {
  std::string out = "ic,t";
  auto cell = [&out](const std::string& v) {
    out.push_back(',');
    out.append(v);
  };
  for (const auto& n : c.e) cell(n);
  for (const auto& n : c.x) cell(n);
  for (const auto& n : c.u) cell(n);
  for (const auto& l : c.loops) out.append(fmt::format(",sigma_{0},disturbance_{0},estimate_{0}", l));
  out.push_back('\n');
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Trajectory& tr = *runs[r].trajectory;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      out.append(std::to_string(r));
      cell(num(tr.t[k]));
      for (double v : tr.e[k]) cell(num(v));
      for (double v : tr.x[k]) cell(num(v));
      for (double v : tr.u[k]) cell(num(v));
      for (std::size_t l = 0; l < c.loops.size(); ++l) {
        cell(num(tr.sigma[k][l]));
        cell(num(tr.disturbance[k][l]));
        cell(num(tr.disturbance_estimate[k][l]));
      }
      out.push_back('\n');
    }
  }
  return out;
}

// gnuplot: 2×2 panels (states, control, σ, disturbance vs estimate), one line per IC.
void write_plot(const fs::path& target, const Columns& c, const std::vector<SimResult>& runs,
                const std::string& title) {
  const std::string ext = target.extension().string();
  // Data: one gnuplot block per IC (separated by two blank lines), same columns as the CSV.
  std::string data;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Trajectory& tr = *runs[r].trajectory;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      data += num(tr.t[k]);
      for (double v : tr.e[k]) data += ' ' + num(v);
      for (double v : tr.u[k]) data += ' ' + num(v);
      for (std::size_t l = 0; l < c.loops.size(); ++l)
        data += ' ' + num(tr.sigma[k][l]) + ' ' + num(tr.disturbance[k][l]) + ' ' +
                num(tr.disturbance_estimate[k][l]);
      data += '\n';
    }
    data += "\n\n";
  }
  const std::size_t ne = c.e.size(), nu = c.u.size(), nl = c.loops.size();
  const std::size_t col_u = 2 + ne, col_loop = 2 + ne + nu;
  GnuplotJob job;
  job.name = "uchosma-sim-plot";
  job.output = "plot" + ext;
  job.data.emplace_back("data.txt", std::move(data));
  std::ostringstream g;
  g << (ext == ".png" ? "set terminal pngcairo size 1400,1000 noenhanced\n"
                      : "set terminal svg size 1400,1000 dynamic noenhanced\n");
  g << "set output " << gnuplot_quote(job.output) << "\n";
  g << "set datafile missing 'nan'\nset grid\nset key outside right top\nset xlabel 't [s]'\n";
  g << "set multiplot layout 2,2 title " << gnuplot_quote(title) << "\n";
  auto series = [&](std::size_t col, const std::string& name, const char* style) {
    std::string s;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      if (!s.empty()) s += ", ";
      s += fmt::format("'data.txt' index {} using 1:{} with lines {} title {}", r, col, style,
                       gnuplot_quote(name + (runs.size() > 1 ? fmt::format(" (ic {})", r) : "")));
    }
    return s;
  };
  auto panel = [&](const std::string& ttl, const std::vector<std::pair<std::size_t, std::string>>& cols,
                   const char* style = "") {
    g << "set title " << gnuplot_quote(ttl) << "\nplot ";
    for (std::size_t i = 0; i < cols.size(); ++i)
      g << (i ? ", " : "") << series(cols[i].first, cols[i].second, style);
    g << "\n";
  };
  std::vector<std::pair<std::size_t, std::string>> states, inputs, sigmas, dist;
  for (std::size_t i = 0; i < ne; ++i) states.push_back({2 + i, c.e[i]});
  for (std::size_t j = 0; j < nu; ++j) inputs.push_back({col_u + j, c.u[j]});
  for (std::size_t l = 0; l < nl; ++l) {
    sigmas.push_back({col_loop + 3 * l, "sigma " + c.loops[l]});
    dist.push_back({col_loop + 3 * l + 1, "disturbance " + c.loops[l]});
    dist.push_back({col_loop + 3 * l + 2, "estimate " + c.loops[l]});
  }
  panel("states (chain coordinates)", states);
  panel("control", inputs);
  panel("sliding variable sigma", sigmas);
  panel("lumped disturbance and its estimate -v", dist, "dt 1");
  g << "unset multiplot\nset output\n";
  job.script = g.str();
  const std::string content = run_gnuplot(job);
  write_file_atomically(target, content);
}

int run(const Options& opt) {
  // Everything that can be bad input is checked before anything is simulated or written.
  Problem problem = load_problem(opt.problem);
  if (!opt.gains.empty()) apply_gains_file(problem, opt.gains);
  if (!opt.controller.empty()) {
    if (!opt.gains.empty()) throw BadInput("--controller: give either --gains or --controller, not both");
    std::string why;
    auto row = resolve_comparison_name(problem, opt.controller, &why);
    if (!row) throw BadInput("--controller: " + why);
    problem.controllers = row->controllers;
  }
  SimOptions so = sim_options_from_problem(problem);
  if (!opt.method.empty()) {
    if (opt.method == "euler") so.settings.method = SimulationMethod::euler;
    else if (opt.method == "implicit") so.settings.method = SimulationMethod::implicit;
    else if (opt.method == "sampled") so.settings.method = SimulationMethod::sampled;
    else throw BadInput("--method: '" + opt.method + "' is not one of euler, implicit, sampled");
  }
  if (opt.horizon > 0.0) so.horizon = opt.horizon;
  if (opt.step > 0.0) so.settings.step = opt.step;
  if (!opt.plot.empty()) {
    const std::string ext = fs::path(opt.plot).extension().string();
    if (ext != ".svg" && ext != ".png") throw BadInput("--plot: '" + opt.plot + "' must end in .svg or .png");
  }
  // The problem reader checks horizon / step against the work limit; the overrides must too, or
  // --step 1e-12 runs for minutes into the work limit instead of being refused.
  if ((opt.horizon > 0.0 || opt.step > 0.0) &&
      std::ceil(so.horizon / so.settings.step) > static_cast<double>(so.settings.max_steps))
    throw BadInput(fmt::format("--horizon/--step: horizon / step = {:g} / {:g} = {:g} steps exceeds "
                               "simulation.max_steps = {}",
                               so.horizon, so.settings.step, std::ceil(so.horizon / so.settings.step),
                               so.settings.max_steps));
  if (opt.horizon > 0.0 && so.dwell >= so.horizon)
    throw BadInput(fmt::format("--horizon: {:g} s must exceed scenario.dwell = {:g} s (a run must stay in the "
                               "ball that long before the horizon to count as settled)",
                               so.horizon, so.dwell));
  const bool need_traj = !opt.csv.empty() || !opt.plot.empty();
  so.record_trajectory = need_traj;
  so.output_rate = opt.rate;
  std::string why;
  if (!so.IsValid(&why)) throw BadInput(why);
  const ClosedLoop loop = make_closed_loop(problem);

  std::vector<std::vector<double>> ics;
  if (!opt.ic.empty()) ics.push_back(parse_ic(opt.ic));
  else ics = problem.scenario.ics;
  if (ics.empty())
    throw BadInput(problem.file.string() + ": the problem has no [scenario] ics; give --ic x1,...,xn");
  std::vector<BatchJob> jobs;
  for (const auto& ic : ics) {
    // Check lengths here so a wrong --ic is bad input, not a crash later.
    BatchJob j;
    j.e0 = ic;
    jobs.push_back(std::move(j));
  }
  BatchSummary summary;
  try {
    summary = simulate_batch(loop, jobs, so, opt.threads);
  } catch (const PlantDomainError& e) {
    throw BadInput(std::string("initial condition not reachable: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  const std::vector<SimResult>& runs = summary.results;
  const Columns cols = column_names(*loop.plant);
  // The plot first: it is the output that can fail for reasons outside our control (gnuplot).
  if (!opt.plot.empty())
    write_plot(opt.plot, cols, runs, problem.name + " (" + std::string(loop.controllers[0]->kind()) + ")");
  if (!opt.csv.empty()) write_file_atomically(opt.csv, csv_text(cols, runs));
  if (!opt.json.empty()) {
    nlohmann::json j;
    if (runs.size() == 1) j = to_json(runs[0]);
    else {
      j = nlohmann::json::array();
      for (const auto& r : runs) j.push_back(to_json(r));
    }
    write_file_atomically(opt.json, j.dump(2) + "\n");
  }
  if (!opt.quiet) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const SimResult& r = runs[i];
      std::string ic;
      for (double v : ics[i]) ic += (ic.empty() ? "" : ",") + num(v);
      std::cout << fmt::format("ic [{}]: {}  settling_time {}  peak_u {:.6g}  total_variation {:.6g}  "
                               "integral_u2 {:.6g}  itae {:.6g}  steps {}{}{}\n",
                               ic, to_string(r.status),
                               r.settling_time ? fmt::format("{:.6g}", *r.settling_time) : "-",
                               r.peak_u, r.total_variation, r.integral_u2, r.itae, r.steps,
                               r.entered_at ? "  (" + entry_note(r) + ")" : "",
                               r.message.empty() ? "" : "  (" + r.message + ")");
    }
  }
  return kExitOk;
}

}  // namespace

int program_main(int argc, char** argv) {
  Options opt;
  CLI::App app{
      "uchosma-sim: simulate a problem's closed loop (plant + controller of each loop) from one\n"
      "initial condition (--ic) or from every entry of the problem's [scenario] ics, with the\n"
      "engine of its [simulation] section (euler, implicit, sampled).\n\n"
      "Exit codes: 0 success (whatever the runs' status), 1 environment failure (gnuplot, file\n"
      "system), 2 bad input (problem/gains file, option, initial condition: message on stderr,\n"
      "nothing written)."};
  app.add_option("PROBLEM", opt.problem, "problem file (TOML, see problems/README.md)")->required();
  app.add_option("--gains", opt.gains,
                 "gains file (JSON: the `controller` object of uchosma-verify --json, as written "
                 "by uchosma-tune) replacing the problem's [controller]");
  app.add_option("--controller", opt.controller,
                 "simulate a comparison row instead of [controller]: the LABEL of a [compare.LABEL] "
                 "table, or a controller kind (then with the registry's example gains)");
  app.add_option("--ic", opt.ic,
                 "initial condition in chain coordinates, comma separated: e1,...,en (a "
                 "state_space plant: its physical states, in `states` order; for "
                 "uniform_sta/sta on a first-order plant: z1,z2); default: the problem's ics");
  app.add_option("--csv", opt.csv,
                 "write the trajectory as CSV: ic index, t, chain coordinates, physical state, "
                 "actuator inputs, then per loop sigma, true lumped disturbance, estimate -v");
  app.add_option("--plot", opt.plot,
                 "write plots with gnuplot (FILE.svg or FILE.png): states, control, sigma, "
                 "disturbance against its estimate");
  app.add_option("--json", opt.json,
                 "write the metrics as JSON: {status, settling_time (null unless settled), entered_at (null unless not settled inside the ball: entered too late to confirm), peak_u, "
                 "total_variation, integral_u2, itae, steps}; a list when several ICs");
  app.add_option("--method", opt.method, "override [simulation] method: euler, implicit or sampled");
  app.add_option("--horizon", opt.horizon, "override [scenario] horizon [s]")->check(CLI::PositiveNumber);
  app.add_option("--step", opt.step, "override [simulation] step [s]")->check(CLI::PositiveNumber);
  app.add_option("--rate", opt.rate,
                 "samples per second in the CSV and the plots (metrics always use every step)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--threads", opt.threads, "worker threads when several ICs (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet", opt.quiet, "print no summary line per initial condition");
  if (const auto code = uchosma::cli::parse_command_line(app, argc, argv, kExitBadInput)) return *code;
  try {
    return run(opt);
  } catch (const BadInput& e) {
    std::cerr << "uchosma-sim: " << e.what() << "\n";
  } catch (const std::exception& e) {
    if (const auto message = uchosma::cli::input_error_message(e, "uchosma-sim", opt.problem)) {
      std::cerr << *message << "\n";
      return kExitBadInput;
    }
    std::cerr << "uchosma-sim: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitBadInput;
}

int main(int argc, char** argv) { return uchosma::cli::run_program(argc, argv, program_main); }
