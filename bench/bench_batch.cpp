// Worst-case settling time over an IC grid: the engine (simulate_batch, thread pool)
// against a plain scalar loop written here (same equations, std::pow, one thread, one trajectory
// at a time). Whole-program timing, not a test.
//
//   bench_batch [--arm N] [--car NX,NY,NZ] [--chain FILE,N] [--threads T] [--horizon S]
//               [--method euler|implicit] [--scalar-engine] [--skip-baseline] [--no-time-tables]
// --no-time-tables: time-only terms evaluated at every step (Expression::set_time_tables_enabled),
// as before they were tabulated per grid (bench/README.md, "Time-only terms tabulated").
// Defaults: robot_arm 32×32 (theorem variant, euler, h = 1e-4, 20 s), car 16×16×4, T = 2.
// --chain: a chain or state_space plant from expressions on a grid of N points along each row of
// its ic_box (problems/mass_spring_friction.toml and bench/pendulum_chain.toml have hand-written
// baselines below; a state_space plant such as problems/pendulum_motor.toml and a law other than
// UCHOSMA, such as problems/uniform_sta.toml's, have none).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "uchosma/controllers/uchosma.hpp"
#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/car.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/sim/simulate.hpp"

using namespace uchosma;
using Clock = std::chrono::steady_clock;

namespace {

double spow(double x, double p) { return x > 0 ? std::pow(x, p) : (x < 0 ? -std::pow(-x, p) : 0.0); }
double sgn(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

struct Law {  // UCHOSMA, written out: the baseline's own copy of eqs. (9)–(12)
  std::vector<double> k, eta, p, q;
  double l1, l2, m1, m2;
  explicit Law(const UchosmaGains& g)
      : k(g.nominal.k), eta(g.nominal.eta), p(g.nominal.p), q(g.nominal.q), l1(g.sta.lambda1),
        l2(g.sta.lambda2), m1(g.sta.mu1), m2(g.sta.mu2) {}
  // returns v_chain; dI, dv
  double eval(const double* e, double I, double v, double* dI, double* dv) const {
    double u0 = 0.0;
    for (std::size_t i = 0; i < k.size(); ++i) u0 -= k[i] * spow(e[i] + eta[i] * spow(e[i], q[i]), p[i]);
    const double s = e[k.size() - 1] - I;
    const double phi1 = m1 * spow(s, 0.5) + m2 * spow(s, 1.5);
    const double phi2 = 0.5 * m1 * m1 * sgn(s) + 2 * m1 * m2 * s + 1.5 * m2 * m2 * spow(s, 2.0);
    *dI = u0;
    *dv = -l2 * phi2;
    return u0 - l1 * phi1 + v;
  }
};

// Settling time on the step grid (last exit from the ε-ball), or −1 when not settled.
struct Settle {
  double eps, ts = 0.0;
  bool in = false;
  void see(double t, double emax) {
    const bool now = emax <= eps;
    if (now && !in) ts = t;
    in = now;
  }
  double result() const { return in ? ts : -1.0; }
};

// Robot arm, paper Sec. 4.1 (robot_arm.hpp): reference sin²t, d = 2 + 4 sin(t/2) + 0.6 sin(10t).
double baseline_robot_arm(const Law& law, double e10, double e20, double h, long long K, double eps) {
  const double J = 3.5, gl = 9.8 * 1.0;
  double x1 = e10 + std::pow(std::sin(0.0), 2), x2 = e20 + std::sin(0.0), I = 0, v = 0;
  Settle st{eps};
  for (long long k = 0;; ++k) {
    const double t = k < K ? static_cast<double>(k) * h : static_cast<double>(K) * h;
    const double e[2] = {x1 - std::pow(std::sin(t), 2), x2 - std::sin(2 * t)};
    st.see(t, std::max(std::abs(e[0]), std::abs(e[1])));
    if (k == K) break;
    double dI, dv;
    const double vc = law.eval(e, I, v, &dI, &dv);
    const double u = J * (vc + (gl / J) * std::cos(x1) + 2 * std::cos(2 * t));
    const double d = 2 + 4 * std::sin(t / 2) + 0.6 * std::sin(10 * t);
    const double dx1 = x2, dx2 = -(gl / J) * std::cos(x1) + u / J + d;
    x1 += h * dx1;
    x2 += h * dx2;
    I += h * dI;
    v += h * dv;
  }
  return st.result();
}

// Car, paper Sec. 4.2: the law written out here; the plant through CarPlant's own methods
// (its chain coordinates and linearising input are 60 lines of closed-form derivatives).
double baseline_car(const Law& law, const CarPlant& car, const std::vector<double>& e0, double h,
                    long long K, double eps) {
  double x[4], e[3], dx[4], u, I = 0, v = 0;
  car.state_from_chain(0.0, e0.data(), x);
  Settle st{eps};
  for (long long k = 0;; ++k) {
    const double t = k < K ? static_cast<double>(k) * h : static_cast<double>(K) * h;
    car.chain_from_state(t, x, e);
    st.see(t, std::max({std::abs(e[0]), std::abs(e[1]), std::abs(e[2])}));
    if (k == K) break;
    double dI, dv;
    const double vc = law.eval(e, I, v, &dI, &dv);
    car.actuator_from_chain(t, x, &vc, &u);
    car.rhs(t, x, &u, dx);
    for (int i = 0; i < 4; ++i) x[i] += h * dx[i];
    I += h * dI;
    v += h * dv;
  }
  return st.result();
}

// The two chain plants of bench/README.md "Chain plants from expressions", written out by hand:
// x2' = f + g (u + d), u = v / g (chain.hpp), the law as above.
double baseline_chain(const Law& law, const std::string& name, double e10, double e20, double h,
                      long long K, double eps) {
  const bool pendulum = name == "pendulum_chain";
  double x1 = e10, x2 = e20, I = 0, v = 0;
  Settle st{eps};
  for (long long k = 0;; ++k) {
    const double t = k < K ? static_cast<double>(k) * h : static_cast<double>(K) * h;
    const double e[2] = {x1, x2};
    st.see(t, std::max(std::abs(e[0]), std::abs(e[1])));
    if (k == K) break;
    double dI, dv;
    const double u = law.eval(e, I, v, &dI, &dv);  // g = 1
    const double f = pendulum ? -9.81 * std::sin(x1) - 0.2 * x2
                              : (-2 * x1 - 0.5 * x2 - 0.3 * std::tanh(x2 / 0.5)) / 1.0;
    const double d = pendulum ? 0.5 * std::sin(2 * t) : 1.0;
    const double dx2 = f + (u + d);
    x1 += h * x2;
    x2 += h * dx2;
    I += h * dI;
    v += h * dv;
  }
  return st.result();
}

std::vector<std::vector<double>> grid(const ScenarioSettings& s, const std::vector<int>& n) {
  std::vector<std::vector<double>> out{{}};
  for (std::size_t d = 0; d < n.size(); ++d) {
    std::vector<std::vector<double>> next;
    for (const auto& p : out)
      for (int i = 0; i < n[d]; ++i) {
        auto q = p;
        const auto [lo, hi] = s.ic_box[d];
        q.push_back(n[d] == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n[d] - 1));
        next.push_back(q);
      }
    out = std::move(next);
  }
  return out;
}

struct Figures {
  double wall = 0, cpu = 0, worst = 0;
  int worst_job = -1;
};

// CPU time of the process (all threads): less sensitive than wall time to other load on the
// machine.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void print(const char* what, const Figures& f, std::size_t n, long long K) {
  const double steps = static_cast<double>(n) * static_cast<double>(K);
  std::printf("  %-34s wall %8.3f s  %9.1f traj/s  %7.1f ns/step/traj  cpu %8.3f s  %7.1f cpu-ns/step/traj"
              "  worst t_s %.4f (job %d)\n",
              what, f.wall, static_cast<double>(n) / f.wall, 1e9 * f.wall / steps, f.cpu,
              1e9 * f.cpu / steps, f.worst, f.worst_job);
}

void run(const char* name, const std::vector<int>& n, int threads, double horizon, bool baseline,
         SimulationMethod method, bool scalar_engine) {
  const std::string file = std::string(name).find('/') != std::string::npos
                               ? std::string(name)
                               : std::string(UCHOSMA_PROBLEMS_DIR) + "/" + name + ".toml";
  Problem p = load_problem(file);
  if (p.controllers[0].kind == "uchosma") p.controllers[0].variant = "theorem";  // others have none
  SimOptions o = sim_options_from_problem(p);
  o.settings.method = method;
  o.settings.step = 1e-4;
  o.horizon = horizon;
  const ClosedLoop loop = make_closed_loop(p);
  const auto ics = grid(p.scenario, n.size() == 1 ? std::vector<int>(p.scenario.ic_box.size(), n[0]) : n);
  std::vector<BatchJob> jobs;
  for (const auto& ic : ics) jobs.push_back({ic, nullptr});
  const long long K = std::llround(o.horizon / o.settings.step);
  const char* mname = method == SimulationMethod::euler ? "euler" : "implicit";
  std::printf("%s: %zu trajectories x %lld steps (%s, h = 1e-4, %.0f s), %s\n", name, jobs.size(), K,
              mname, o.horizon, runs_on_vector_engine(loop, o) ? "vector engine" : "scalar engine");
  for (int variant = 0; variant < (scalar_engine ? 3 : 2); ++variant) {
    const bool dist = variant != 1;
    o.disturbance_metrics = dist;
    o.vector_lanes = variant < 2;  // variant 2: the scalar engine on the same jobs
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    const BatchSummary s = simulate_batch(loop, jobs, o, threads);
    Figures f;
    f.wall = std::chrono::duration<double>(Clock::now() - t0).count();
    f.cpu = cpu_seconds() - c0;
    f.worst = s.worst_settling_time;
    f.worst_job = s.worst_job;
    const std::string label = std::string(variant == 2 ? "scalar engine, " : "engine, ") +
                              std::to_string(threads) + " threads" +
                              (dist ? ", all metrics" : ", no F metrics");
    print(label.c_str(), f, jobs.size(), K);
  }
  // The baseline loop is Euler; against an `implicit` run it is a lower bound on the cost of a
  // hand-written implicit loop (which adds the super-twisting solve).
  if (!baseline || loop.plant->kind() == "state_space") return;
  const auto* uc = dynamic_cast<const UchosmaController*>(loop.controllers[0].get());
  if (!uc) return;  // the hand-written baselines are UCHOSMA's
  const Law law(uc->gains());
  const auto* car = dynamic_cast<const CarPlant*>(loop.plant.get());
  const bool chain = loop.plant->kind() == "chain";
  if (chain && p.name != "mass_spring_friction" && p.name != "pendulum_chain") return;
  Figures f;
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  for (std::size_t j = 0; j < ics.size(); ++j) {
    const double ts = car     ? baseline_car(law, *car, ics[j], o.settings.step, K, o.eps)
                      : chain ? baseline_chain(law, p.name, ics[j][0], ics[j][1], o.settings.step, K, o.eps)
                              : baseline_robot_arm(law, ics[j][0], ics[j][1], o.settings.step, K, o.eps);
    const double key = ts < 0 ? INFINITY : ts;
    if (f.worst_job < 0 || key > f.worst) f.worst = key, f.worst_job = static_cast<int>(j);
  }
  f.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  f.cpu = cpu_seconds() - c0;
  print(method == SimulationMethod::euler ? "baseline (scalar, std::pow, 1 thread)"
                                          : "baseline EULER (scalar, std::pow, 1 thread)",
        f, ics.size(), K);
}

std::vector<int> parse_list(const char* s) {
  std::vector<int> v;
  for (const char* p = s; *p;) {
    v.push_back(std::atoi(p));
    const char* c = std::strchr(p, ',');
    if (!c) break;
    p = c + 1;
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  int arm = 32, threads = 2;
  std::vector<int> car = {16, 16, 4};
  std::string chain_file;
  int chain_n = 16;
  double horizon = 20.0;
  bool baseline = true, scalar_engine = false;
  SimulationMethod method = SimulationMethod::euler;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--arm" && i + 1 < argc) arm = std::atoi(argv[++i]);
    else if (a == "--car" && i + 1 < argc) car = parse_list(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--horizon" && i + 1 < argc) horizon = std::atof(argv[++i]);
    else if (a == "--skip-baseline") baseline = false;
    else if (a == "--chain" && i + 1 < argc) {
      const std::string v = argv[++i];
      const auto comma = v.rfind(',');
      chain_file = v.substr(0, comma);
      if (comma != std::string::npos) chain_n = std::atoi(v.c_str() + comma + 1);
    }
    else if (a == "--scalar-engine") scalar_engine = true;
    else if (a == "--no-time-tables") Expression::set_time_tables_enabled(false);
    else if (a == "--method" && i + 1 < argc && std::string(argv[i + 1]) == "euler") method = SimulationMethod::euler, ++i;
    else if (a == "--method" && i + 1 < argc && std::string(argv[i + 1]) == "implicit") method = SimulationMethod::implicit, ++i;
    else {
      std::fprintf(stderr,
                   "usage: bench_batch [--arm N] [--car NX,NY,NZ] [--chain FILE,N] [--threads T] [--horizon S] "
                   "[--method euler|implicit] [--scalar-engine] [--skip-baseline] [--no-time-tables]\n"
                   "  (--arm 0 or --car 0 skips that problem; --scalar-engine adds a row with the\n"
                   "  scalar engine on the same jobs; the hand-written baseline is Euler only)\n");
      return 2;
    }
  }
  if (arm > 0) run("robot_arm", {arm, arm}, threads, horizon, baseline, method, scalar_engine);
  if (!car.empty() && car[0] > 0) run("car", car, threads, horizon, baseline, method, scalar_engine);
  if (!chain_file.empty())
    run(chain_file.c_str(), {chain_n}, threads, horizon, baseline, method, scalar_engine);
  return 0;
}
