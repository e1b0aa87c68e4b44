// The lane path of Lemma 1's σ-subsystem (sigma_lanes.hpp): 2W runs per pass, on a pair of
// vectors (lane_pair.hpp: the two halves' chains of dependent operations overlap). A lane that
// ends is refilled with the next point, so a batch costs about its total number of steps / 2W
// whatever the spread of the runs' lengths; each lane's run depends on its own point only
// (sigma_subsystem.hpp), so the order and the number of points change nothing.
#include "sim/vector/sigma_lanes.hpp"

#ifdef UCHOSMA_SIMD_KERNELS

#include "sim/vector/lane_flatten.hpp"
#include "sim/vector/lane_math.hpp"
#include "sim/vector/lane_pair.hpp"

namespace uchosma::sim_detail::lanes {

namespace {

/// Steps between two looks at which lanes have ended.
constexpr int kStepsPerLook = 64;

template <class V>
UCHOSMA_LANE_FLATTEN void run_lanes(const SigmaSubsystem& s, const double* sigma0, const double* xi0,
                                    std::size_t n, SigmaOutcome* out) {
  using Ops = ScalarOps<V>;
  constexpr int LW = static_cast<int>(sizeof(V) / sizeof(double));
  alignas(64) double sg[LW], xi[LW], k[LW], since[LW], live[LW];
  long point[LW];  // the point a lane runs, −1 for none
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
  for (int i = 0; i < LW; ++i) fill(i);
  for (;;) {
    SigmaState<V> st{load_lanes<V>(sg), load_lanes<V>(xi), load_lanes<V>(k), load_lanes<V>(since)};
    auto running = load_lanes<V>(live) != V(0.0);
    if (!Ops::any(running)) break;
    for (int j = 0; j < kStepsPerLook && Ops::any(running); ++j) running = sigma_subsystem_step(s, &st, running);
    store_lanes(sg, st.sigma);
    store_lanes(xi, st.xi);
    store_lanes(k, st.k);
    store_lanes(since, st.since);
    store_lanes(live, Ops::select(running, V(1.0), V(0.0)));
    for (int i = 0; i < LW; ++i) {
      if (point[i] < 0 || live[i] != 0.0) continue;
      out[point[i]].steps = k[i];
      out[point[i]].since = since[i];
      fill(i);
    }
  }
}

void run(const SigmaSubsystem& s, const double* sigma0, const double* xi0, std::size_t n, SigmaOutcome* out) {
  run_lanes<Vec2>(s, sigma0, xi0, n, out);
}

}  // namespace

SigmaKernel sigma_kernel() { return &run; }

}  // namespace uchosma::sim_detail::lanes

#else  // no SIMD path in this build

namespace uchosma::sim_detail::lanes {
SigmaKernel sigma_kernel() { return nullptr; }
}  // namespace uchosma::sim_detail::lanes

#endif
