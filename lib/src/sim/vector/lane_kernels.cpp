// The SIMD step of the vector engine (lane_kernels.hpp has the contract): a generic driver over
// the plant and law templates, instantiated here for the lane type. Compiled with
// -ffp-contract=off, so a·b + c stays two roundings as in the scalar code; the differences from
// it are the vector sin/cos/tan, ∛ and pow only.
#include "sim/vector/lane_kernels.hpp"

#ifdef UCHOSMA_SIMD_KERNELS

#include <type_traits>

#include "sim/metrics_point.hpp"
#include "sim/sampled_steps.hpp"
#include "sim/saturation.hpp"
#include "sim/vector/lane_flatten.hpp"
#include "sim/vector/lane_math.hpp"
#include "sim/vector/lane_pair.hpp"
#include "uchosma/controllers/comparison_laws.hpp"
#include "uchosma/controllers/uchosma_loop.hpp"
#include "uchosma/plants/car_model.hpp"
#include "uchosma/plants/chain_model.hpp"
#include "uchosma/plants/helicopter_model.hpp"
#include "uchosma/plants/robot_arm_model.hpp"
#include "uchosma/plants/state_space_model.hpp"

namespace uchosma::sim_detail::lanes {

namespace {

using Ops = ScalarOps<Vec>;

struct Rows {
  double* soa;
  int cap;
  double* operator[](int r) const { return soa + static_cast<long>(r) * cap; }
};

template <class V>
MetricLanes<V> load_metrics(const Rows& R, int m, int c) {
  MetricLanes<V> s;
  s.last_inside = load_lanes<V>(R[m + 0] + c);
  s.candidate_ts = load_lanes<V>(R[m + 1] + c);
  s.sup_sigma = load_lanes<V>(R[m + 2] + c);
  s.sup_dist = load_lanes<V>(R[m + 3] + c);
  s.peak_u = load_lanes<V>(R[m + 4] + c);
  s.tv = load_lanes<V>(R[m + 5] + c);
  s.iu2 = load_lanes<V>(R[m + 6] + c);
  s.itae = load_lanes<V>(R[m + 7] + c);
  return s;
}

template <class V>
void store_metrics(const Rows& R, int m, int c, const MetricLanes<V>& s) {
  store_lanes(R[m + 0] + c, s.last_inside);
  store_lanes(R[m + 1] + c, s.candidate_ts);
  store_lanes(R[m + 2] + c, s.sup_sigma);
  store_lanes(R[m + 3] + c, s.sup_dist);
  store_lanes(R[m + 4] + c, s.peak_u);
  store_lanes(R[m + 5] + c, s.tv);
  store_lanes(R[m + 6] + c, s.iu2);
  store_lanes(R[m + 7] + c, s.itae);
}

// UCHOSMA_LANE_FLATTEN (sim/vector/lane_flatten.hpp): every call into the models is inlined
// into the chunk. In Release the file compiled in ~26 s of CPU with its 70 (plant, law) pairs (24 s
// with 64, 18 s with 54; GCC 12, bench/README.md "Compile time of the lane kernels"); the sampled
// point per pair (sampled_chunk) and the RK4 substep per plant make it 1.8× that (bench/README.md,
// "sampled on the vector engine"), so one translation unit still serves.

// A law's extra settling coordinates per loop (engine.cpp settling_coordinates): z_v + F for the
// first-order super-twisting laws (Law::aug = 1, paper eq. 5), none for the others.
template <class Law>
constexpr int law_aug() {
  if constexpr (requires { Law::aug; }) return Law::aug;
  else return 0;
}

// The point's end, the same for every method: sliding_errors, settling_coordinates and the
// metrics (observe_metrics), then the rows e, u, x', F, σ and ok.
template <class P, class Law, class V = Vec>
typename ScalarOps<V>::Mask observe_point(const StepInput& in, const RowMap& M, const Rows& R, int c,
                                          typename ScalarOps<V>::Mask ok, const V* e, const V* z,
                                          const V* F, const V* sigma, const V* u, const V* dx) {
  using O = ScalarOps<V>;
  constexpr int nx = P::nx, ne = P::ne, nu = P::nu, nl = P::nloops, lz = Law::nz;
  // sliding_errors and settling_coordinates (engine.cpp): over the measured loops; a law's extra
  // coordinates (law_aug) follow the chain's, one loop after the other.
  constexpr int la = law_aug<Law>(), n_err = ne + nl * la;
  V sigma_abs(0.0), dist_err(0.0), err[n_err];
  for (int i = 0; i < ne; ++i) err[i] = e[i];
  if constexpr (la > 0)
    for (int l = 0; l < nl; ++l) err[ne + l] = z[l * lz + Law::v_index] + F[l];
  for (int l = 0; l < nl; ++l) {
    if (!in.measure_all && !in.loop_measured[l]) {
      for (int i = 0; i < P::loop_order[l]; ++i) err[P::loop_offset[l] + i] = V(0.0);
      if constexpr (la > 0) err[ne + l] = V(0.0);
      continue;
    }
    if (!Law::has_sta) continue;  // sliding_errors: loops with a super-twisting part only
    sigma_abs = O::max(sigma_abs, O::abs(sigma[l]));
    if (in.need_F)
      dist_err = O::max(dist_err, O::abs(Law::disturbance_estimate(z + l * lz) - F[l]));
  }
  MetricLanes<V> m = load_metrics<V>(R, M.m, c);
  V u_prev[nu];
  for (int j = 0; j < nu; ++j) u_prev[j] = load_lanes<V>(R[M.uprev + j] + c);
  observe_metrics(m, ok, in.t, in.h, in.eps, err, n_err, u, u_prev, nu,
                  in.measure_all ? nullptr : in.loop_measured, in.have_prev, sigma_abs, dist_err);
  store_metrics(R, M.m, c, m);
  for (int j = 0; j < nu; ++j) store_lanes(R[M.uprev + j] + c, u_prev[j]);
  for (int i = 0; i < ne; ++i) store_lanes(R[M.e + i] + c, e[i]);
  for (int j = 0; j < nu; ++j) store_lanes(R[M.u + j] + c, u[j]);
  for (int i = 0; i < nx; ++i) store_lanes(R[M.dx + i] + c, dx[i]);
  for (int l = 0; l < nl; ++l) {
    store_lanes(R[M.F + l] + c, F[l]);
    store_lanes(R[M.sigma + l] + c, sigma[l]);
  }
  store_lanes(R[M.ok] + c, O::select(ok, V(1.0), V(0.0)));
  return ok;
}

// One chunk of W lanes (V = Vec) or two (V = Vec2, lane_pair.hpp) at column c:
// FixedStepLane::step's point, on the models' templates.
template <class P, class Law, class V = Vec>
UCHOSMA_LANE_FLATTEN typename ScalarOps<V>::Mask chunk(const typename P::Params& pp, const typename Law::Params* lp, const StepInput& in,
           const RowMap& M, const Rows& R, int c) {
  constexpr int nx = P::nx, ne = P::ne, nu = P::nu, nl = P::nloops, lz = Law::nz, nz = nl * lz;
  constexpr int nza = nz > 0 ? nz : 1;  // array sizes (a law may have no internal state)
  // Without a super-twisting part `implicit` is explicit Euler (as FixedStepLane).
  const bool implicit = in.implicit && Law::has_sta;
  using O = ScalarOps<V>;
  V x[nx], z[nza];
  for (int i = 0; i < nx; ++i) x[i] = load_lanes<V>(R[M.x + i] + c);
  for (int j = 0; j < nz; ++j) z[j] = load_lanes<V>(R[M.z + j] + c);
  const auto local = [&] {  // the chain's f, g, d depend on t as well
    if constexpr (requires { P::local(pp, in.t, x); }) return P::local(pp, in.t, x);
    else return P::local(pp, x);
  }();
  // One spare row for a first-order chain: nested_hosm_psi's loop over e[1..r−1] runs no time for
  // r = 1, which GCC's -Warray-bounds cannot see through the runtime r.
  V e[ne > 1 ? ne : 2];
  P::chain(pp, in.tt, local, x, e);
  V vchain[nl], dz[nza], sigma[nl], u0[nl];
  for (int l = 0; l < nl; ++l)
    Law::evaluate(lp[l], e + P::loop_offset[l], z + l * lz, &vchain[l], dz + l * lz, &sigma[l], &u0[l]);
  const V d[1] = {in.d_per_lane ? load_lanes<V>(R[M.d] + c) : V(in.d)};
  V F[nl], zn[nza];
  for (int l = 0; l < nl; ++l) F[l] = V(0.0);
  // The lumped disturbances along the flow dx: F_l = (last chain coordinate of loop l)' − v_l.
  auto lumped = [&](const V* dxs) {
    V de[ne];
    P::chain_rate(pp, in.tt, local, x, dxs, de);
    for (int l = 0; l < nl; ++l) F[l] = de[P::loop_offset[l] + P::loop_order[l] - 1] - vchain[l];
  };
  if (implicit) {  // F along the flow with the explicit input, then the law's implicit step
    V u_ex[nu], dx_ex[nx];
    P::actuator(pp, in.tt, local, x, vchain, u_ex);
    for (int j = 0; j < nu; ++j) u_ex[j] = saturate_input(u_ex[j], in.u_limit[j]);
    P::rhs(pp, in.tt, local, x, u_ex, d, dx_ex);
    lumped(dx_ex);
    for (int j = 0; j < nz; ++j) zn[j] = z[j] + V(in.h_implicit) * dz[j];
    if (in.h_implicit > 0.0)
      for (int l = 0; l < nl; ++l)
        Law::implicit_step(lp[l], in.h_implicit, z + l * lz, u0[l], sigma[l], F[l], &vchain[l], zn + l * lz);
  } else {
    for (int j = 0; j < nz; ++j) zn[j] = dz[j];
  }
  V u[nu];
  P::actuator(pp, in.tt, local, x, vchain, u);
  for (int j = 0; j < nu; ++j) u[j] = saturate_input(u[j], in.u_limit[j]);
  const V limit(in.divergence_limit);
  auto ok = V(0.0) == V(0.0);
  for (int i = 0; i < nx; ++i) ok = ok && (O::abs(x[i]) <= limit);
  for (int j = 0; j < nz; ++j) ok = ok && O::isfinite(z[j]);
  for (int j = 0; j < nu; ++j) ok = ok && O::isfinite(u[j]);
  V dx[nx];
  P::rhs(pp, in.tt, local, x, u, d, dx);
  if (in.need_F && !implicit) lumped(dx);
  for (int j = 0; j < nz; ++j) store_lanes(R[M.zn + j] + c, zn[j]);
  return observe_point<P, Law, V>(in, M, R, c, ok, e, z, F, sigma, u, dx);
}

// The plant's local terms at time t (the chain's f, g, d depend on t as well).
template <class P>
auto local_at(const typename P::Params& pp, double t, const Vec* x) {
  if constexpr (requires { P::local(pp, t, x); }) return P::local(pp, t, x);
  else return P::local(pp, x);
}

// One chunk of W lanes at column c: run_sampled's grid point (sampled.cpp), in its order of
// operations. At a sample the law runs on the quantised measurement and the actuator's saturated
// output and v_chain are held (rows u, vchain) with z_next = z + (t_next − t) z' (row zn);
// between samples they are read back. σ is that of the true state with the controller's I.
template <class P, class Law>
UCHOSMA_LANE_FLATTEN Mask sampled_chunk(const typename P::Params& pp, const typename Law::Params* lp,
                                        const StepInput& in, const RowMap& M, const Rows& R, int c) {
  constexpr int nx = P::nx, ne = P::ne, nu = P::nu, nl = P::nloops, lz = Law::nz, nz = nl * lz;
  constexpr int nza = nz > 0 ? nz : 1;
  Vec x[nx], z[nza];
  for (int i = 0; i < nx; ++i) x[i] = load(R[M.x + i] + c);
  for (int j = 0; j < nz; ++j) z[j] = load(R[M.z + j] + c);
  const auto local = local_at<P>(pp, in.t, x);
  Vec e[ne > 1 ? ne : 2];  // a spare row for r = 1, as in chunk
  P::chain(pp, in.tt, local, x, e);
  Vec vchain[nl], u[nu];
  if (in.sample) {
    Vec em[ne > 1 ? ne : 2];
    for (int i = 0; i < ne; ++i) em[i] = e[i];
    for (int l = 0; l < nl; ++l)
      if (in.quantum[l] > 0.0) {  // xsimd::nearbyint rounds half to even, as std::nearbyint
        const Vec q(in.quantum[l]);
        Vec& e1 = em[P::loop_offset[l]];
        e1 = q * xsimd::nearbyint(e1 / q);
      }
    Vec dz[nza], sigma_c[nl], u0[nl];
    for (int l = 0; l < nl; ++l)
      Law::evaluate(lp[l], em + P::loop_offset[l], z + l * lz, &vchain[l], dz + l * lz, &sigma_c[l], &u0[l]);
    P::actuator(pp, in.tt, local, x, vchain, u);
    for (int j = 0; j < nu; ++j) u[j] = saturate_input(u[j], in.u_limit[j]);
    for (int j = 0; j < nz; ++j) store(R[M.zn + j] + c, z[j] + Vec(in.dt_next) * dz[j]);
    for (int l = 0; l < nl; ++l) store(R[M.vchain + l] + c, vchain[l]);
  } else {
    for (int l = 0; l < nl; ++l) vchain[l] = load(R[M.vchain + l] + c);
    for (int j = 0; j < nu; ++j) u[j] = load(R[M.u + j] + c);
  }
  const Vec limit(in.divergence_limit);
  Mask ok = Vec(0.0) == Vec(0.0);
  for (int i = 0; i < nx; ++i) ok = ok && (xsimd::abs(x[i]) <= limit);
  for (int j = 0; j < nz; ++j) ok = ok && xsimd::isfinite(z[j]);
  for (int j = 0; j < nu; ++j) ok = ok && xsimd::isfinite(u[j]);
  Vec sigma[nl];
  for (int l = 0; l < nl; ++l)
    sigma[l] = in.sigma_e[l] < 0 ? Vec(std::numeric_limits<double>::quiet_NaN())
                                 : e[in.sigma_e[l]] - (in.integral_z[l] >= 0 ? z[in.integral_z[l]] : Vec(0.0));
  // x' with the held input: the rate along the flow (F, RateTracker) and RK4's first stage.
  const Vec d[1] = {Vec(in.d)};
  Vec dx[nx], F[nl];
  P::rhs(pp, in.tt, local, x, u, d, dx);
  for (int l = 0; l < nl; ++l) F[l] = Vec(0.0);
  if (in.need_F) {
    Vec de[ne];
    P::chain_rate(pp, in.tt, local, x, dx, de);
    for (int l = 0; l < nl; ++l) F[l] = de[P::loop_offset[l] + P::loop_order[l] - 1] - vchain[l];
  }
  return observe_point<P, Law>(in, M, R, c, ok, e, z, F, sigma, u, dx);
}

// One RK4 substep of W lanes at column c (sampled_steps.hpp, as sampled.cpp's Rk4Propagator).
template <class P>
UCHOSMA_LANE_FLATTEN void rk4_chunk(const typename P::Params& pp, const Rk4Input& in, const RowMap& M,
                                    const Rows& R, int c) {
  constexpr int nx = P::nx, nu = P::nu;
  Vec x[nx], u[nu], k1[nx], k2[nx], k3[nx], k4[nx], y[nx];
  for (int i = 0; i < nx; ++i) x[i] = load(R[M.x + i] + c);
  for (int j = 0; j < nu; ++j) u[j] = load(R[M.u + j] + c);
  auto rhs = [&](int stage, double ts, const Vec* xs, Vec* dx) {
    const Vec d[1] = {Vec(in.d[stage])};
    P::rhs(pp, in.tt[stage], local_at<P>(pp, ts, xs), xs, u, d, dx);
  };
  if (in.k1_is_dx)
    for (int i = 0; i < nx; ++i) k1[i] = load(R[M.dx + i] + c);
  else
    rhs(0, in.t, x, k1);
  rk4_substep(nx, in.t, in.h, x, k1, k2, k3, k4, y, rhs);
  for (int i = 0; i < nx; ++i) store(R[M.x + i] + c, x[i]);
}

template <class P>
void rk4(const void* plant, const Rk4Input& in, const RowMap& M, double* soa, int cap, int n) {
  const auto& pp = *static_cast<const typename P::Params*>(plant);
  const Rows R{soa, cap};
  for (int c = 0; c < n; c += W) rk4_chunk<P>(pp, in, M, R, c);
}

template <class P>
struct IsChainModel : std::false_type {};
template <int N>
struct IsChainModel<ChainModel<N>> : std::true_type {};

// ExactChainPropagator::advance on W lanes at column c (sampled_steps.hpp): x_n' at the nodes with
// x(t0) and the held u, then the closed form.
template <class P>
UCHOSMA_LANE_FLATTEN void exact_chunk(const typename P::Params& pp, const ExactInput& in, const RowMap& M,
                                      const Rows& R, int c) {
  constexpr int n = P::nx, nu = P::nu;
  Vec x[n], u[nu], a[5], tmp[n];
  for (int i = 0; i < n; ++i) x[i] = load(R[M.x + i] + c);
  for (int j = 0; j < nu; ++j) u[j] = load(R[M.u + j] + c);
  for (int q = 0; q < 5; ++q) {
    const Vec d[1] = {Vec(0.0)};  // the chain's d is in its local terms
    Vec dx[n];
    P::rhs(pp, in.tt[q], local_at<P>(pp, in.t0 + in.s[q], x), x, u, d, dx);
    a[q] = dx[n - 1];
  }
  exact_chain_advance(n, in.tau, in.s, a, x, tmp);
  for (int i = 0; i < n; ++i) store(R[M.x + i] + c, x[i]);
}

template <class P>
void exact(const void* plant, const ExactInput& in, const RowMap& M, double* soa, int cap, int n) {
  const auto& pp = *static_cast<const typename P::Params*>(plant);
  const Rows R{soa, cap};
  for (int c = 0; c < n; c += W) exact_chunk<P>(pp, in, M, R, c);
}

// The plants whose euler/implicit point runs two chunks per pass (lane_pair.hpp): the built-in
// ones. Chains and state_space plants call their compiled expressions W lanes at a time.
template <class P>
constexpr bool kRunsInPairs =
    std::is_same_v<P, RobotArmModel> || std::is_same_v<P, CarModel> || std::is_same_v<P, HelicopterModel>;

// Whether the first `lanes` lanes of a point are ok: a partial last chunk, whose other lanes are
// scratch columns.
template <class V>
bool first_lanes_ok(const typename ScalarOps<V>::Mask& ok, int lanes) {
  alignas(64) double okv[2 * W];
  store_lanes(okv, ScalarOps<V>::select(ok, V(1.0), V(0.0)));
  for (int i = 0; i < lanes; ++i)
    if (okv[i] == 0.0) return false;
  return true;
}

template <class P, class Law, bool Sampled>
bool step(const void* plant, const void* law, const StepInput& in, const RowMap& M, double* soa,
          int cap, int n) {
  const auto& pp = *static_cast<const typename P::Params*>(plant);
  const auto* lp = static_cast<const typename Law::Params*>(law);
  const Rows R{soa, cap};
  Mask all_ok = Vec(0.0) == Vec(0.0);
  for (int c = 0; c < n;) {
    if constexpr (!Sampled && kRunsInPairs<P>) {
      if (n - c > W && c + 2 * W <= cap) {  // more than one vector's worth left: both in one pass
        const Mask2 ok = chunk<P, Law, Vec2>(pp, lp, in, M, R, c);
        if (c + 2 * W <= n) all_ok = all_ok && ok.a && ok.b;
        else if (!first_lanes_ok<Vec2>(ok, n - c)) return false;
        c += 2 * W;
        continue;
      }
    }
    const Mask ok = Sampled ? sampled_chunk<P, Law>(pp, lp, in, M, R, c) : chunk<P, Law>(pp, lp, in, M, R, c);
    if (c + W <= n) all_ok = all_ok && ok;
    else if (!first_lanes_ok<Vec>(ok, n - c)) return false;
    c += W;
  }
  return xsimd::all(all_ok);
}

void advance(const RowMap& M, double* soa, int cap, int n, double h, bool implicit) {
  const Rows R{soa, cap};
  const Vec hv(h);
  for (int c = 0; c < n; c += W) {
    for (int i = 0; i < M.nx; ++i)
      store(R[M.x + i] + c, load(R[M.x + i] + c) + hv * load(R[M.dx + i] + c));
    for (int j = 0; j < M.nz; ++j) {
      const Vec zn = load(R[M.zn + j] + c);
      store(R[M.z + j] + c, implicit ? zn : load(R[M.z + j] + c) + hv * zn);
    }
  }
}

// The kernels of a pair: `euler`/`implicit`, `sampled`'s point and the plant's RK4 substep.
template <class P, class Law>
PairKernels kernels() {
  if constexpr (IsChainModel<P>::value) return {&step<P, Law, false>, &step<P, Law, true>, &rk4<P>, &exact<P>};
  else return {&step<P, Law, false>, &step<P, Law, true>, &rk4<P>, nullptr};
}

}  // namespace

// Plants of one loop of order N from expressions, with the laws that exist for order N (N = 1..6
// for chains, 1..4 for state_space plants, whose r ≤ N ≤ 4): UCHOSMA, Bhat–Bernstein's and linear
// for every N; nested_hosm for N ≤ 4 (kNestedHosmLawOrder); the super-twisting laws (uniform_sta,
// sta) for N = 1; hostc for N = 2, 3; twisting, ctsmc and quasi_continuous for N = 2.
// P is ChainModel<N> (f, g, d compiled: expr/codegen.hpp) or StateSpaceModel<N> (relative
// degree N, the normal form compiled).
template <class P, int N>
PairKernels order_kernel(int law_kind) {
  if (law_kind == kLinear) return kernels<P, LinearLoopModel>();
  if constexpr (N <= kNestedHosmLawOrder)
    if (law_kind == kNestedHosm) return kernels<P, NestedHosmLoopModel>();
  if (law_kind == kUchosma) return kernels<P, UchosmaLoopModel>();
  if (law_kind == kNominal) return kernels<P, NominalLoopModel>();
  if constexpr (N == 1)
    if (law_kind == kSuperTwisting) return kernels<P, SuperTwistingLoopModel>();
  if constexpr (N == 2 || N == 3)
    if (law_kind == kHostc) return kernels<P, HostcLoopModel>();
  if constexpr (N == 2) {
    if (law_kind == kTwisting) return kernels<P, TwistingLoopModel>();
    if (law_kind == kCtsmc) return kernels<P, CtsmcLoopModel>();
    if (law_kind == kQuasiContinuous) return kernels<P, QuasiContinuousLoopModel>();
  }
  return {};
}

PairKernels pair_kernels(int plant_kind, int law_kind) {
  static_assert(kMinLaneChainOrder == 1 && kMaxLaneChainOrder == 6 && kMaxLaneStateSpaceStates == 4);
  if (plant_kind == kChain1) return order_kernel<ChainModel<1>, 1>(law_kind);
  if (plant_kind == kChain1 + 1) return order_kernel<ChainModel<2>, 2>(law_kind);
  if (plant_kind == kChain1 + 2) return order_kernel<ChainModel<3>, 3>(law_kind);
  if (plant_kind == kChain1 + 3) return order_kernel<ChainModel<4>, 4>(law_kind);
  if (plant_kind == kChain1 + 4) return order_kernel<ChainModel<5>, 5>(law_kind);
  if (plant_kind == kChain1 + 5) return order_kernel<ChainModel<6>, 6>(law_kind);
  if (plant_kind == kStateSpace1) return order_kernel<StateSpaceModel<1>, 1>(law_kind);
  if (plant_kind == kStateSpace1 + 1) return order_kernel<StateSpaceModel<2>, 2>(law_kind);
  if (plant_kind == kStateSpace1 + 2) return order_kernel<StateSpaceModel<3>, 3>(law_kind);
  if (plant_kind == kStateSpace1 + 3) return order_kernel<StateSpaceModel<4>, 4>(law_kind);
  // One line per plant and law with a lane model.
  if (law_kind == kUchosma) {
    if (plant_kind == kRobotArm) return kernels<RobotArmModel, UchosmaLoopModel>();
    if (plant_kind == kCar) return kernels<CarModel, UchosmaLoopModel>();
    if (plant_kind == kHelicopter) return kernels<HelicopterModel, UchosmaLoopModel>();
  }
  if (law_kind == kNominal) {
    if (plant_kind == kRobotArm) return kernels<RobotArmModel, NominalLoopModel>();
    if (plant_kind == kCar) return kernels<CarModel, NominalLoopModel>();
    if (plant_kind == kHelicopter) return kernels<HelicopterModel, NominalLoopModel>();
  }
  // The comparison laws (comparison_laws.hpp), on the plants whose loops have their order: the
  // arm's and the helicopter's loops are of order 2, the car's of order 3.
  if (law_kind == kLinear) {
    if (plant_kind == kRobotArm) return kernels<RobotArmModel, LinearLoopModel>();
    if (plant_kind == kCar) return kernels<CarModel, LinearLoopModel>();
    if (plant_kind == kHelicopter) return kernels<HelicopterModel, LinearLoopModel>();
  }
  if (law_kind == kTwisting) {  // n = 2 only
    if (plant_kind == kRobotArm) return kernels<RobotArmModel, TwistingLoopModel>();
    if (plant_kind == kHelicopter) return kernels<HelicopterModel, TwistingLoopModel>();
  }
  if (law_kind == kCtsmc) {  // n = 2 only
    if (plant_kind == kRobotArm) return kernels<RobotArmModel, CtsmcLoopModel>();
    if (plant_kind == kHelicopter) return kernels<HelicopterModel, CtsmcLoopModel>();
  }
  if (law_kind == kHostc) {  // n = 2, 3
    if (plant_kind == kRobotArm) return kernels<RobotArmModel, HostcLoopModel>();
    if (plant_kind == kCar) return kernels<CarModel, HostcLoopModel>();
    if (plant_kind == kHelicopter) return kernels<HelicopterModel, HostcLoopModel>();
  }
  if (law_kind == kNestedHosm) {  // n = 1..4
    if (plant_kind == kRobotArm) return kernels<RobotArmModel, NestedHosmLoopModel>();
    if (plant_kind == kCar) return kernels<CarModel, NestedHosmLoopModel>();
    if (plant_kind == kHelicopter) return kernels<HelicopterModel, NestedHosmLoopModel>();
  }
  if (law_kind == kQuasiContinuous) {  // n = 2 only
    if (plant_kind == kRobotArm) return kernels<RobotArmModel, QuasiContinuousLoopModel>();
    if (plant_kind == kHelicopter) return kernels<HelicopterModel, QuasiContinuousLoopModel>();
  }
  return {};
}
AdvanceKernel advance_kernel() { return &advance; }
int lane_width() { return W; }


}  // namespace uchosma::sim_detail::lanes

#else  // no SIMD path in this build

namespace uchosma::sim_detail::lanes {
PairKernels pair_kernels(int, int) { return {}; }
AdvanceKernel advance_kernel() { return nullptr; }
int lane_width() { return 1; }
}  // namespace uchosma::sim_detail::lanes

#endif
