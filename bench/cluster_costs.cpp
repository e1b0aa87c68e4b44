// The per-run costs of the cluster model (bench/README.md, "MPI"; docs/cluster.md): CPU seconds
// of one closed-loop run of problems/chain3.toml (third-order chain, implicit, h = 1e-4, 25 s)
// over an N×N×N grid of its IC box on one thread, the bytes of its outcome on the wire, and the
// encoding and decoding time per outcome (every rank decodes every outcome of a loop).
//
//   cluster_costs [N]     (default 4: 64 runs)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "sim/distribution.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

using namespace uchosma;

namespace {
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 4;
  const Problem problem = load_problem(std::string(UCHOSMA_PROBLEMS_DIR) + "/chain3.toml");
  const ClosedLoop loop = make_closed_loop(problem);
  const SimOptions opt = sim_options_from_problem(problem);
  std::vector<BatchJob> jobs;
  const auto& box = problem.scenario.ic_box;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        auto at = [&](int d, int m) { return box[d].first + (box[d].second - box[d].first) * (n > 1 ? m / (n - 1.0) : 0.5); };
        jobs.push_back({{at(0, i), at(1, j), at(2, k)}, nullptr});
      }
  const double c0 = cpu_seconds(), w0 = wall_seconds();
  const BatchSummary b = simulate_batch(loop, jobs, opt, 1);
  const double cpu = cpu_seconds() - c0, wall = wall_seconds() - w0;
  long long steps = 0, settled = 0;
  for (const auto& r : b.results) {
    steps += r.steps;
    settled += r.status == SimStatus::settled;
  }
  std::printf("chain3: %zu runs (%lld settled), %.4g s CPU, %.4g s wall on 1 thread: %.4g s CPU per run, "
              "%.4g steps per run, %.4g ns CPU per step\n",
              jobs.size(), settled, cpu, wall, cpu / jobs.size(), double(steps) / jobs.size(), 1e9 * cpu / steps);

  // The wire: the batch's outcomes, encoded and decoded 200 times.
  std::string bytes;
  const int reps = 200;
  const double e0 = wall_seconds();
  for (int rep = 0; rep < reps; ++rep) {
    bytes.clear();
    for (const auto& r : b.results) sim_detail::append_slot(bytes, r, nullptr);
  }
  const double enc = (wall_seconds() - e0) / (reps * double(b.results.size()));
  std::vector<SimResult> back(b.results.size());
  std::exception_ptr err;
  const double d0 = wall_seconds();
  for (int rep = 0; rep < reps; ++rep) {
    const char* p = bytes.data();
    for (auto& r : back) sim_detail::read_slot(p, bytes.data() + bytes.size(), &r, &err);
  }
  const double dec = (wall_seconds() - d0) / (reps * double(b.results.size()));
  std::printf("wire: %.4g bytes per outcome, encode %.4g ns, decode %.4g ns per outcome\n",
              double(bytes.size()) / b.results.size(), 1e9 * enc, 1e9 * dec);
  return 0;
}
