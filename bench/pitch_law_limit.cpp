// pitch_law_limit: the best worst-case settling time the UCHOSMA law family can reach on the
// helicopter's pitch loop with no disturbance to reject, under helicopter_pitch.toml's actuator
// bound (bench/README.md says how it was used).
//
// With integral_start = 1 and no disturbance, sigma(0) = 0 and v(0) = 0 stay zero, so UCHOSMA's
// input is its nominal part alone (docs/theory.md section 3, eq. 9):
//   u0 = -k1 sig(s1)^a1 - k2 sig(s2)^a2,  s_i = x_i + eta_i sig(x_i)^(1/a_i),  a1 = a/(2-a), a2 = a,
// on the ideal pitch loop x1' = x2, x2' = u0 (eq. 29 without gravity and without the yaw motor's
// cross torque), whose actuator is V_p = (Jp/Kpp)(u0 + (Bp/Jp) x2) (the plant's actuator map).
// This program is independent of the library: its own simulation (semi-implicit Euler, h = 1e-4,
// horizon 3 s, settled = max(|x1|, |x2|) <= 1e-3 from t_s to the horizon), over the starts of
// helicopter_pitch.toml's 3x3 pitch grid (x1 in {-0.5, 0, 0.5}, x2 in {-1, 0, 1}; the law is odd,
// so 4 starts suffice), under the problem's constraints: alpha in [0.2, 0.95], k in [0.1, 100],
// eta in [0.01, 1) (gain_dominance k_i > chi_i Delta0^(1-a_i) with Delta0 = 1), Hurwitz margin
// >= 0.1 for s^2 + a2 s + a1, a_i = k_i + chi_i, and peak |V_p| <= Vmax.
// Search: N seeded uniform samples of (log k, log eta, alpha), then NLopt's LN_NELDERMEAD from
// the 8 best (infeasible points valued 1e9). The answer is confirmed with the toolkit:
// bench/helicopter_pitch_ideal.toml carries the gains this program found.
//
// Usage: build/bench/pitch_law_limit [N samples = 3000] [Vmax = 4.7167] [seed = 7]
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <utility>
#include <vector>

namespace {

constexpr double kJp = 0.0384, kKpp = 0.204, kBp = 0.8;  // Table 1
constexpr double kStep = 1e-4, kEps = 1e-3, kHorizon = 3.0;
constexpr double kInfeasible = 1e9;

double sig(double x, double p) { return std::copysign(std::pow(std::fabs(x), p), x); }

struct Law {
  double k1, k2, eta1, eta2, alpha;
  // parameters as searched: log k1, log k2, log eta1, log eta2, alpha
  static Law from(const double* v) {
    return {std::exp(v[0]), std::exp(v[1]), std::exp(v[2]), std::exp(v[3]), v[4]};
  }
};

struct Run {
  double settling;  ///< t_s, or kInfeasible when not settled / cut off
  double peak;      ///< peak |V_p| so far
};

// One start; gives up once t passes `cutoff` outside the band or the peak passes vmax.
Run simulate(const Law& law, double x1, double x2, double vmax, double cutoff) {
  const double a2 = law.alpha, a1 = law.alpha / (2.0 - law.alpha);
  double t = 0.0, entered = 0.0, peak = 0.0;
  bool inside = false;
  for (long step = 0; t < kHorizon; ++step, t = step * kStep) {
    const double s1 = x1 + law.eta1 * sig(x1, 1.0 / a1), s2 = x2 + law.eta2 * sig(x2, 1.0 / a2);
    const double u0 = -law.k1 * sig(s1, a1) - law.k2 * sig(s2, a2);
    peak = std::max(peak, std::fabs((kJp / kKpp) * (u0 + (kBp / kJp) * x2)));
    if (peak > vmax) return {kInfeasible, peak};
    const bool now = std::max(std::fabs(x1), std::fabs(x2)) <= kEps;
    if (now && !inside) entered = t;
    inside = now;
    if (!inside && t > cutoff) return {kInfeasible, peak};
    x2 += kStep * u0;
    x1 += kStep * x2;
  }
  return {inside ? entered : kInfeasible, peak};
}

bool admissible(const Law& law) {
  if (!(law.alpha >= 0.2 && law.alpha <= 0.95)) return false;
  if (!(law.eta1 < 1.0 && law.eta2 < 1.0)) return false;  // gain_dominance, Delta0 = 1
  const double a1 = law.k1 * (1.0 + law.eta1), a2 = law.k2 * (1.0 + law.eta2);
  const double disc = a2 * a2 - 4.0 * a1;
  const double max_re = disc >= 0.0 ? (-a2 + std::sqrt(disc)) / 2.0 : -a2 / 2.0;
  return max_re <= -0.1;
}

double worst_settling(const Law& law, double vmax, double cutoff, double* peak = nullptr) {
  if (!admissible(law)) return kInfeasible;
  static constexpr double starts[4][2] = {{0.5, 1.0}, {0.5, -1.0}, {0.5, 0.0}, {0.0, 1.0}};
  double worst = 0.0, p = 0.0;
  for (const auto& s : starts) {
    const Run r = simulate(law, s[0], s[1], vmax, cutoff);
    worst = std::max(worst, r.settling);
    p = std::max(p, r.peak);
    if (worst >= kInfeasible) return kInfeasible;
  }
  if (peak) *peak = p;
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  const int samples = argc > 1 ? std::atoi(argv[1]) : 3000;
  const double vmax = argc > 2 ? std::atof(argv[2]) : 4.7167;
  const unsigned seed = argc > 3 ? static_cast<unsigned>(std::atoi(argv[3])) : 7u;
  if (samples < 1 || !(vmax > 0.0)) {
    std::fprintf(stderr, "usage: %s [samples >= 1] [Vmax > 0] [seed]\n", argv[0]);
    return 2;
  }
  const std::vector<double> lower = {std::log(0.1), std::log(0.1), std::log(0.01), std::log(0.01), 0.2};
  const std::vector<double> upper = {std::log(100.0), std::log(100.0), std::log(0.999), std::log(0.999), 0.95};

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::pair<double, std::vector<double>>> best;  // the 8 best feasible samples
  double cutoff = kHorizon;
  for (int i = 0; i < samples; ++i) {
    std::vector<double> v(5);
    for (int j = 0; j < 5; ++j) v[j] = lower[j] + unit(rng) * (upper[j] - lower[j]);
    const double j = worst_settling(Law::from(v.data()), vmax, cutoff);
    if (j >= kInfeasible) continue;
    best.emplace_back(j, v);
    std::sort(best.begin(), best.end());
    if (best.size() > 8) best.pop_back();
    if (best.size() == 8) cutoff = best.back().first;
  }
  std::printf("%d samples (seed %u), Vmax %.5g: %zu feasible kept, best %.4f s\n", samples, seed,
              vmax, best.size(), best.empty() ? NAN : best.front().first);

  double vmax_data = vmax;  // the objective's data pointer
  double overall = kInfeasible;
  std::vector<double> argbest;
  for (const auto& [start_value, start] : best) {
    nlopt::opt opt(nlopt::LN_NELDERMEAD, 5);
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_initial_step({0.3, 0.3, 0.3, 0.3, 0.05});
    opt.set_maxeval(600);
    opt.set_min_objective(
        [](unsigned, const double* x, double*, void* data) {
          return worst_settling(Law::from(x), *static_cast<double*>(data), kHorizon);
        },
        &vmax_data);
    std::vector<double> x = start;
    double value = start_value;
    try {
      opt.optimize(x, value);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "Nelder-Mead stopped: %s\n", e.what());
    }
    const Law law = Law::from(x.data());
    std::printf("from %.4f -> %.4f s: k = (%.4f, %.4f), eta = (%.4f, %.4f), alpha = %.4f\n",
                start_value, value, law.k1, law.k2, law.eta1, law.eta2, law.alpha);
    if (value < overall) overall = value, argbest = x;
  }
  if (argbest.empty()) {
    std::printf("no feasible gains found\n");
    return 3;
  }
  const Law law = Law::from(argbest.data());
  double peak = 0.0;
  const double worst = worst_settling(law, vmax, kHorizon, &peak);
  std::printf("best: worst settling %.4f s, peak |V_p| %.5f\n[controller.pitch]\nalpha = %.6g\n"
              "k = [%.6g, %.6g]\neta = [%.6g, %.6g]\nintegral_start = 1.0\n",
              worst, peak, law.alpha, law.k1, law.k2, law.eta1, law.eta2);
  return 0;
}
