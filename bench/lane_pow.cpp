// lane_pow: the vector engine's x^p on lanes (lib/src/sim/vector/lane_math.hpp, pow_positive)
// beside SLEEF's deterministic pow, SLEEF's exp(p log x) and glibc's std::pow one value at a time
// (the hand-written loop), for the law's powers ⌈x⌋^q, ⌈s⌋^p with a general exponent (the tuner
// searches α, so p = α_i and q = 1/α_i are general). Standalone like sleef_lanes.cpp (not a
// test, not in `all`: `cmake --build build --target lane_pow`, or the build line below).
//   1. latency: ns per call of a dependent chain x ← pow(x, p) + 1, what one 8-lane chunk of the
//      law sees (s = x + η ⌈x⌋^q, then ⌈s⌋^p);
//   2. throughput: ns per 8-lane call over 4096 independent arguments (L1);
//   3. accuracy: max ulps against the long double powl, per |p ln x| range.
// bench/README.md "The lane power" has the figures.
//   g++ -O2 -std=c++20 -march=x86-64-v4 -ffp-contract=off -Ilib/src -Ilib/include
//       -Wno-uninitialized bench/lane_pow.cpp -lsleef -o /tmp/lane_pow && nice -n 19 /tmp/lane_pow
// (GCC 12 warns, wrongly, of uninitialised values inside its AVX-512 intrinsics.)
#include <sleef.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "sim/vector/lane_math.hpp"

namespace {

namespace lm = uchosma::sim_detail::lanes;
using lm::Vec;
constexpr int W = lm::W;
static_assert(W == 8, "compile with -march=x86-64-v4 (AVX-512: 8 doubles per vector)");
constexpr double kP = 0.6552777;  // α of a default robot_arm tune; 1/α is the other exponent

struct Impl {
  std::string name;
  std::function<Vec(const Vec&, double)> f;
};

std::vector<Impl> impls() {
  return {
      {"lane_math pow_positive", [](const Vec& x, double p) { return lm::pow_positive(x, p); }},
      {"SLEEF finz pow u10", [](const Vec& x, double p) { return Vec(Sleef_finz_powd8_u10avx512f(x, Vec(p))); }},
      {"SLEEF finz exp(p log x) u10",
       [](const Vec& x, double p) { return Vec(Sleef_finz_expd8_u10avx512f(Vec(p) * Vec(Sleef_finz_logd8_u10avx512f(x)))); }},
      {"glibc std::pow, lane by lane",
       [](const Vec& x, double p) {
         alignas(64) double v[W];
         x.store_aligned(v);
         for (double& e : v) e = std::pow(e, p);
         return Vec::load_aligned(v);
       }},
  };
}

template <class F>
double median_of(int runs, F f) {
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) t.push_back(f());
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

double latency_ns(const Impl& im) {
  return median_of(7, [&] {
    Vec x(1.7);
    const int n = 400000;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) x = im.f(x, kP) + Vec(1.0);
    const auto t1 = std::chrono::steady_clock::now();
    volatile double sink = x.get(0);
    (void)sink;
    return std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
  });
}

double throughput_ns(const Impl& im, const std::vector<double>& xs) {
  return median_of(7, [&] {
    Vec acc(0.0);
    const int passes = 200;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < passes; ++r)
      for (std::size_t i = 0; i < xs.size(); i += W) acc += im.f(Vec::load_unaligned(&xs[i]), kP);
    const auto t1 = std::chrono::steady_clock::now();
    volatile double sink = acc.get(0);
    (void)sink;
    return std::chrono::duration<double, std::nano>(t1 - t0).count() / (passes * double(xs.size()) / W);
  });
}

double ulps_vs_powl(double got, double x, double p) {
  const long double ref = std::pow(static_cast<long double>(x), static_cast<long double>(p));
  const double r = static_cast<double>(ref);
  const double ulp = std::nextafter(std::abs(r), INFINITY) - std::abs(r);
  return static_cast<double>(std::abs(static_cast<long double>(got) - ref) / ulp);
}

}  // namespace

int main() {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> xs(4096);
  for (double& x : xs) x = std::pow(10.0, 3.0 * u(g));  // the law's |x| and |s|: 1e-3 .. 1e3
  const std::vector<Impl> im = impls();
  std::printf("%-30s %12s %14s\n", "x^p, p = 0.6552777", "latency ns", "ns / 8 lanes");
  for (const Impl& i : im) std::printf("%-30s %12.2f %14.2f\n", i.name.c_str(), latency_ns(i), throughput_ns(i, xs));
  // accuracy: p from the tuner's α range [0.5, 0.95] and its inverses, x log-uniform over
  // 1e-300 .. 1e300, grouped by |p ln x|
  const char* ranges[] = {"|p ln x| < 1", "1 .. 10", "10 .. 100", "100 .. 699"};
  std::printf("\nmax ulps against powl (200 000 vectors)\n%-30s", "");
  for (const char* r : ranges) std::printf(" %12s", r);
  std::printf("\n");
  for (const Impl& i : im) {
    double worst[4] = {};
    std::mt19937_64 h(11);
    std::uniform_real_distribution<double> ua(0.5, 0.95);
    for (int t = 0; t < 200000; ++t) {
      const double a = ua(h), p = t % 2 ? a : 1.0 / a;
      alignas(64) double in[W], out[W];
      for (double& x : in) x = std::pow(10.0, 300.0 * u(h) / (t % 3 + 1) / (t % 7 == 0 ? 100.0 : 1.0));
      i.f(Vec::load_aligned(in), p).store_aligned(out);
      for (int l = 0; l < W; ++l) {
        const double y = std::abs(p * std::log(in[l]));
        if (!(y < 699.0)) continue;
        const int b = y < 1 ? 0 : y < 10 ? 1 : y < 100 ? 2 : 3;
        worst[b] = std::max(worst[b], ulps_vs_powl(out[l], in[l], p));
      }
    }
    std::printf("%-30s", i.name.c_str());
    for (double w : worst) std::printf(" %12.3f", w);
    std::printf("\n");
  }
}
