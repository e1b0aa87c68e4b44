// The SIMD step of the vector Euler engine (lane_kernels.hpp has the contract). The scalar
// references these lines follow, operation for operation: FixedStepLane::step (fixed_step.cpp),
// evaluate_laws' fast path and StaCoefficients::phis (engine.hpp), nominal_control_compiled
// (uchosma_law.hpp), RobotArmPlant and CarPlant (robot_arm.cpp, car.cpp), MetricsAccumulator::
// observe (engine.cpp). Compiled with -ffp-contract=off, so a·b + c stays two roundings as in the
// scalar code; the differences from it are the vector cos/sin/tan, ∛ and pow only.
#include "sim/vector/lane_kernels.hpp"

#ifdef UCHOSMA_SIMD_KERNELS

#include <limits>

#include "sim/vector/lane_math.hpp"

namespace uchosma::sim_detail::lanes {

namespace {

struct Rows {
  double* soa;
  int cap;
  double* operator[](int r) const { return soa + static_cast<long>(r) * cap; }
};

// The chain input and internal rates of UCHOSMA's fast split (evaluate_laws).
struct LawOut {
  Vec vchain, dI, dv, sigma;
};

LawOut law(const LawParams& g, const Vec* e, const Vec& I, const Vec& v) {
  Vec u0(0.0);
  for (int i = 0; i < g.n; ++i) {
    const Vec inner = signed_power(g.q[i].kind, g.q[i].n, g.q[i].p, e[i]);
    const Vec s = e[i] + Vec(g.eta[i]) * inner;
    const Vec outer = signed_power(g.p[i].kind, g.p[i].n, g.p[i].p, s);
    u0 = u0 - Vec(g.k[i]) * outer;
  }
  const Vec sg = e[g.n - 1] - I;
  // StaCoefficients::phis
  const Vec a = xsimd::abs(sg);
  const Vec r = xsimd::sqrt(a);
  const Vec sgn = sign(sg);
  const Vec mu1(g.mu1), mu2(g.mu2);
  const Vec p1 = sgn * r * (mu1 + mu2 * a);
  const Vec p2 = Vec(0.5) * mu1 * mu1 * sgn + Vec(2.0) * mu1 * mu2 * (g.corrected ? sg : a) +
                 Vec(1.5) * mu2 * mu2 * sg * a;
  LawOut o;
  o.vchain = u0 - Vec(g.lambda1) * p1 + v;
  o.dI = u0;
  o.dv = -Vec(g.lambda2) * p2;
  o.sigma = sg;
  return o;
}

Vec saturate(const StepInput& in, const Vec& u) {
  if (!(in.u_limit > 0.0)) return u;
  const Vec lo(-in.u_limit), hi(in.u_limit);  // std::clamp(u, lo, hi): NaN stays NaN
  return xsimd::select(u < lo, lo, xsimd::select(hi < u, hi, u));
}

// MetricsAccumulator::observe on one chunk, committed only where ok.
void observe(const StepInput& in, const Rows& R, int c, const Mask& ok, const Vec* err, int n_err,
             const Vec& u, const Vec& sigma_abs, const Vec& dist_err) {
  Vec emax(0.0);
  Mask finite = Vec(0.0) == Vec(0.0);
  for (int i = 0; i < n_err; ++i) {
    const Vec a = xsimd::abs(err[i]);
    const Mask up = !(a <= emax);
    finite = finite && !(up && xsimd::isnan(a));
    emax = xsimd::select(up, a, emax);
  }
  const Mask inside = finite && (emax <= Vec(in.eps));
  const Mask was_inside = load(R[kLastInside] + c) != Vec(0.0);
  const Mask enter = inside && !was_inside;
  Vec ts = load(R[kCandidateTs] + c), ss = load(R[kSupSigma] + c), sd = load(R[kSupDist] + c);
  ts = xsimd::select(enter, Vec(in.t), ts);
  ss = xsimd::select(enter, Vec(0.0), ss);
  sd = xsimd::select(enter, Vec(0.0), sd);
  ss = xsimd::select(inside, std_max(ss, sigma_abs), ss);
  sd = xsimd::select(inside, std_max(sd, dist_err), sd);
  const Vec last = xsimd::select(inside, Vec(1.0), Vec(0.0));

  const Vec peak = std_max(load(R[kPeakU] + c), xsimd::abs(u));
  const Vec u2 = Vec(0.0) + u * u;
  Vec tv = load(R[kTv] + c);
  if (in.have_prev) tv = tv + xsimd::abs(u - load(R[kUPrev] + c));
  const Vec iu2 = load(R[kIu2] + c) + Vec(in.h) * u2;
  const Vec itae = load(R[kItae] + c) + Vec(in.h) * Vec(in.t) * emax;

  auto commit = [&](int row, const Vec& value) {
    store(R[row] + c, xsimd::select(ok, value, load(R[row] + c)));
  };
  commit(kCandidateTs, ts);
  commit(kSupSigma, ss);
  commit(kSupDist, sd);
  commit(kLastInside, last);
  commit(kPeakU, peak);
  commit(kTv, tv);
  commit(kUPrev, u);
  commit(kIu2, iu2);
  commit(kItae, itae);
}

// The common tail of both plants: ok test, F, σ, metrics.
Mask finish_point(const StepInput& in, const Rows& R, int c, int nx, const Vec* x, const Vec& I,
                  const Vec& v, const Vec& u, const LawOut& lo, const Vec* e, int ne,
                  const Vec& de_last) {
  const Vec limit(in.divergence_limit);
  Mask ok = xsimd::isfinite(I) && xsimd::isfinite(v) && xsimd::isfinite(u);
  for (int i = 0; i < nx; ++i) ok = ok && (xsimd::abs(x[i]) <= limit);
  Vec F(0.0), dist_err(0.0);
  if (in.need_F) {
    F = de_last - lo.vchain;
    dist_err = std_max(Vec(0.0), xsimd::abs(-v - F));  // disturbance_estimate = −v
    store(R[kF] + c, F);
  }
  const Vec sigma_abs = std_max(Vec(0.0), xsimd::abs(lo.sigma));
  observe(in, R, c, ok, e, ne, u, sigma_abs, dist_err);
  store(R[kOk] + c, xsimd::select(ok, Vec(1.0), Vec(0.0)));
  return ok;
}

void store_law(const Rows& R, int c, const LawOut& lo, const Vec& u) {
  store(R[kU] + c, u);
  store(R[kSigma] + c, lo.sigma);
  store(R[kDI] + c, lo.dI);
  store(R[kDV] + c, lo.dv);
}

// RobotArmPlant: e = x − (r, r'); u = J (v + (g l / J) cos x1 + r''); x2' = −(g l_t / J_t) cos x1
// + u / J_t + d; e2' = x2' − r''.
Mask robot_arm_chunk(const LawParams& g, const PlantParams& P, const StepInput& in, const Rows& R,
                     int c) {
  const Vec x[2] = {load(R[kX0] + c), load(R[kX1] + c)};
  const Vec I = load(R[kI] + c), v = load(R[kV] + c);
  const Vec e[2] = {x[0] - Vec(in.r0), x[1] - Vec(in.r1)};
  const LawOut lo = law(g, e, I, v);
  const Vec cx = sin_cos(x[0]).c;
  Vec u = Vec(P.J) * (lo.vchain + Vec(P.gl_J) * cx + Vec(in.r2));
  u = saturate(in, u);
  const Vec d = in.d_per_lane ? load(R[kD] + c) : Vec(in.d);
  const Vec dx1 = Vec(-P.gtl_Jt) * cx + u / Vec(P.Jt) + d;
  store(R[kE0] + c, e[0]);
  store(R[kE1] + c, e[1]);
  store(R[kDx0] + c, x[1]);
  store(R[kDx1] + c, dx1);
  store_law(R, c, lo, u);
  return finish_point(in, R, c, 2, x, I, v, u, lo, e, 2, dx1 - Vec(in.r2));
}

// CarPlant: car_local, chain_terms, actuator_from_chain, rhs, chain_rate.
Mask car_chunk(const LawParams& g, const PlantParams& P, const StepInput& in, const Rows& R,
               int c) {
  const Vec x[4] = {load(R[kX0] + c), load(R[kX1] + c), load(R[kX2] + c), load(R[kX3] + c)};
  const Vec I = load(R[kI] + c), v = load(R[kV] + c);
  const double Vs = P.V, Ls = P.L, a = P.a, w = P.w;
  const Vec V(Vs), VL(Vs / Ls);
  const SinCos tX = sin_cos(Vec(w) * x[0]);
  const Vec G = Vec(a) * tX.s + Vec(P.c);
  const Vec G1 = Vec(a * w) * tX.c;
  const Vec G2 = Vec(-a * w * w) * tX.s;
  const Vec G3 = Vec(-a * w * w * w) * tX.c;
  const SinCos tp = sin_cos(x[2]);
  const SinCos tt = sin_cos(x[3]);
  const Vec cp = tp.c, sp = tp.s, ct = tt.c;
  const Vec omega = VL * (tt.s / tt.c);
  const Vec A = cp + G1 * sp;
  // chain_terms
  const Vec A_dot = omega * (G1 * cp - sp) + V * G2 * cp * sp;
  const Vec e[3] = {x[1] - G, V * (sp - G1 * cp), V * (A * omega - V * G2 * cp * cp)};
  const Vec f = V * (A_dot * omega - V * V * G3 * cp * cp * cp + Vec(2.0) * V * G2 * cp * sp * omega);
  const Vec g1 = V * A * VL / (ct * ct);
  const LawOut lo = law(g, e, I, v);
  // actuator_from_chain: NaN where g1 is 0 or not finite (the run reports divergence)
  const Mask singular = (g1 == Vec(0.0)) || !xsimd::isfinite(g1);
  Vec u = xsimd::select(singular, Vec(std::numeric_limits<double>::quiet_NaN()),
                        (lo.vchain - f) / g1);
  u = saturate(in, u);
  // rhs
  const Vec dx0 = V * cp, dx1 = V * sp, dx2 = omega;  // (V/L) tan θ: the expression of omega
  const Vec d = in.d_per_lane ? load(R[kD] + c) : Vec(in.d);
  const Vec dx3 = P.chain_channel ? u + d / g1 : u + d;
  // chain_rate: e3' = ∂e3/∂X X' + ∂e3/∂ψ ψ' + ∂e3/∂θ θ'
  const Vec dA_dX = G2 * sp, dA_dpsi = -sp + G1 * cp;
  const Vec de3_dX = V * (dA_dX * omega - V * G3 * cp * cp);
  const Vec de3_dpsi = V * (dA_dpsi * omega + Vec(2.0) * V * G2 * cp * sp);
  const Vec de3_dtheta = V * A * VL / (ct * ct);
  const Vec de3 = de3_dX * dx0 + de3_dpsi * dx2 + de3_dtheta * dx3;
  for (int i = 0; i < 3; ++i) store(R[kE0 + i] + c, e[i]);
  store(R[kDx0] + c, dx0);
  store(R[kDx1] + c, dx1);
  store(R[kDx2] + c, dx2);
  store(R[kDx3] + c, dx3);
  store_law(R, c, lo, u);
  return finish_point(in, R, c, 4, x, I, v, u, lo, e, 3, de3);
}

bool step(const LawParams& g, const PlantParams& P, const StepInput& in, double* soa, int cap,
          int n) {
  const Rows R{soa, cap};
  Mask all_ok = Vec(0.0) == Vec(0.0);
  for (int c = 0; c < n; c += W) {
    const Mask ok = P.kind == PlantKind::robot_arm ? robot_arm_chunk(g, P, in, R, c)
                                                    : car_chunk(g, P, in, R, c);
    if (c + W <= n) {
      all_ok = all_ok && ok;
    } else {  // a partial last chunk: only its first n − c lanes count
      alignas(64) double okv[W];
      store(okv, xsimd::select(ok, Vec(1.0), Vec(0.0)));
      for (int i = 0; i < n - c; ++i)
        if (okv[i] == 0.0) return false;
    }
  }
  return xsimd::all(all_ok);
}

void advance(double* soa, int cap, int n, int nx, double h) {
  const Rows R{soa, cap};
  const Vec hv(h);
  for (int c = 0; c < n; c += W) {
    for (int i = 0; i < nx; ++i)
      store(R[kX0 + i] + c, load(R[kX0 + i] + c) + hv * load(R[kDx0 + i] + c));
    store(R[kI] + c, load(R[kI] + c) + hv * load(R[kDI] + c));
    store(R[kV] + c, load(R[kV] + c) + hv * load(R[kDV] + c));
  }
}

}  // namespace

StepKernel step_kernel() { return &step; }
AdvanceKernel advance_kernel() { return &advance; }
int lane_width() { return W; }

}  // namespace uchosma::sim_detail::lanes

#else  // no SIMD path in this build

namespace uchosma::sim_detail::lanes {
StepKernel step_kernel() { return nullptr; }
AdvanceKernel advance_kernel() { return nullptr; }
int lane_width() { return 1; }
}  // namespace uchosma::sim_detail::lanes

#endif
