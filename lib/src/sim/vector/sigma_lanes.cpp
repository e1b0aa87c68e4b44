// The lane path of Lemma 1's σ-subsystem (sigma_lanes.hpp): W runs per instruction. A lane that
// ends is refilled with the next point, so a batch costs about its total number of steps / W
// whatever the spread of the runs' lengths; each lane's run depends on its own point only
// (sigma_subsystem.hpp), so the order and the number of points change nothing.
#include "sim/vector/sigma_lanes.hpp"

#ifdef UCHOSMA_SIMD_KERNELS

#include "sim/vector/lane_flatten.hpp"
#include "sim/vector/lane_math.hpp"

namespace uchosma::sim_detail::lanes {

namespace {

/// Steps between two looks at which lanes have ended.
constexpr int kStepsPerLook = 64;

UCHOSMA_LANE_FLATTEN void run(const SigmaSubsystem& s, const double* sigma0, const double* xi0,
                              std::size_t n, SigmaOutcome* out) {
  alignas(64) double sg[W], xi[W], k[W], since[W], live[W];
  long point[W];  // the point a lane runs, −1 for none
  std::size_t next = 0;
  auto fill = [&](int i) {
    if (next < n) {
      point[i] = static_cast<long>(next);
      sg[i] = sigma0[next];
      xi[i] = xi0[next];
      ++next;
    } else {
      point[i] = -1;
      sg[i] = 0.0;
      xi[i] = 0.0;
    }
    // sigma_initial_state, lane by lane (the lane keeps its own step count)
    k[i] = 0.0;
    since[i] = sg[i] == 0.0 && xi[i] == 0.0 ? 0.0 : -1.0;
    live[i] = point[i] >= 0 ? 1.0 : 0.0;
  };
  for (int i = 0; i < W; ++i) fill(i);
  for (;;) {
    SigmaState<Vec> st{load(sg), load(xi), load(k), load(since)};
    Mask running = load(live) != Vec(0.0);
    if (!xsimd::any(running)) break;
    for (int j = 0; j < kStepsPerLook && xsimd::any(running); ++j)
      running = sigma_subsystem_step(s, &st, running);
    store(sg, st.sigma);
    store(xi, st.xi);
    store(k, st.k);
    store(since, st.since);
    store(live, xsimd::select(running, Vec(1.0), Vec(0.0)));
    for (int i = 0; i < W; ++i) {
      if (point[i] < 0 || live[i] != 0.0) continue;
      out[point[i]].steps = k[i];
      out[point[i]].since = since[i];
      fill(i);
    }
  }
}

}  // namespace

SigmaKernel sigma_kernel() { return &run; }

}  // namespace uchosma::sim_detail::lanes

#else  // no SIMD path in this build

namespace uchosma::sim_detail::lanes {
SigmaKernel sigma_kernel() { return nullptr; }
}  // namespace uchosma::sim_detail::lanes

#endif
