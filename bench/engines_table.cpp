// Every shipped problem's own scenario (its grid and ics, horizon, step, controller) per method,
// on the vector engine and on the scalar engine: the worst case each finds and the CPU each
// spends, as one Markdown table (bench/README.md, "engines_table"). Whole-program timing, not a
// test; bench/engines_table.sh runs it over problems/*.toml.
//
//   engines_table [--threads T] [--methods euler,implicit,sampled] PROBLEM.toml...
//
// A method the vector engine does not run (or a plant or law it has no lane model for) is run
// once, on the scalar engine, and its row says so. CPU is the process's (std::clock), so with
// --threads 1 (the default) it is one core's work whatever else the machine does.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

using namespace uchosma;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Run {
  double cpu = 0.0, steps = 0.0, worst = 0.0;
  int worst_job = -1;
  SimEngine engine = SimEngine::scalar_fixed_step;  ///< SimResult::engine of the worst job
};

Run run(const ClosedLoop& loop, const std::vector<BatchJob>& jobs, const SimOptions& o, int threads) {
  const double c0 = cpu_seconds();
  const BatchSummary s = simulate_batch(loop, jobs, o, threads);
  Run r;
  r.cpu = cpu_seconds() - c0;
  for (const SimResult& res : s.results) r.steps += static_cast<double>(res.steps);
  r.worst = s.worst_settling_time;
  r.worst_job = s.worst_job;
  if (r.worst_job >= 0) r.engine = s.results[static_cast<std::size_t>(r.worst_job)].engine;
  return r;
}

std::string worst_text(const Run& r) {
  char buf[64];
  if (std::isinf(r.worst)) std::snprintf(buf, sizeof buf, "not settled (IC %d)", r.worst_job);
  else std::snprintf(buf, sizeof buf, "%.6g s (IC %d)", r.worst, r.worst_job);
  return buf;
}

const char* method_name(SimulationMethod m) {
  return m == SimulationMethod::euler ? "euler" : m == SimulationMethod::implicit ? "implicit" : "sampled";
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 1;
  std::vector<SimulationMethod> methods = {SimulationMethod::euler, SimulationMethod::implicit,
                                           SimulationMethod::sampled};
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--methods" && i + 1 < argc) {
      methods.clear();
      const std::string v = argv[++i];
      for (std::size_t p = 0; p <= v.size();) {
        const std::size_t c = std::min(v.find(',', p), v.size());
        const std::string m = v.substr(p, c - p);
        if (m == "euler") methods.push_back(SimulationMethod::euler);
        else if (m == "implicit") methods.push_back(SimulationMethod::implicit);
        else if (m == "sampled") methods.push_back(SimulationMethod::sampled);
        else {
          std::fprintf(stderr, "engines_table: unknown method '%s' (euler, implicit, sampled)\n", m.c_str());
          return 2;
        }
        p = c + 1;
      }
    } else if (!a.empty() && a[0] != '-') {
      files.push_back(a);
    } else {
      std::fprintf(stderr, "usage: engines_table [--threads T] [--methods euler,implicit,sampled] PROBLEM.toml...\n");
      return 2;
    }
  }
  std::printf("| problem | ICs | method | vector engine cpu-ns/step/traj | scalar engine cpu-ns/step/traj | ratio | worst case, vector | worst case, scalar |\n");
  std::printf("|---|---:|---|---:|---:|---:|---|---|\n");
  for (const std::string& file : files) {
    try {
      const Problem p = load_problem(file);
      const ClosedLoop loop = make_closed_loop(p);
      std::vector<BatchJob> jobs;
      const auto ics = p.scenario.initial_conditions();
      for (const auto& ic : ics) jobs.push_back({ic, nullptr});
      for (SimulationMethod m : methods) {
        SimOptions o = sim_options_from_problem(p);
        o.settings.method = m;
        o.vector_lanes = false;
        const Run scalar = run(loop, jobs, o, threads);
        o.vector_lanes = true;
        const bool lanes = runs_on_vector_engine(loop, o);
        const double s_ns = 1e9 * scalar.cpu / scalar.steps;
        if (!lanes) {
          std::printf("| %s | %zu | %s | — (scalar engine only) | %.1f | — | — | %s |\n", p.name.c_str(), jobs.size(),
                      method_name(m), s_ns, worst_text(scalar).c_str());
        } else {
          const Run vec = run(loop, jobs, o, threads);
          const double v_ns = 1e9 * vec.cpu / vec.steps;
          std::printf("| %s | %zu | %s | %.1f%s | %.1f | %.1f× | %s | %s |\n", p.name.c_str(), jobs.size(),
                      method_name(m), v_ns, vec.engine == SimEngine::vector_lanes ? "" : " (ran scalar!)", s_ns, s_ns / v_ns,
                      worst_text(vec).c_str(), worst_text(scalar).c_str());
        }
        std::fflush(stdout);
      }
    } catch (const std::exception& e) {
      std::printf("| %s | | | error: %s | | | | |\n", file.c_str(), e.what());
    }
  }
  return 0;
}
