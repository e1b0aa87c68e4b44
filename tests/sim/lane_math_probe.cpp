// Compiled with the SIMD flags of lane_kernels.cpp (tests/CMakeLists.txt); see
// lane_math_probe.hpp.
#include "sim/lane_math_probe.hpp"

#include "sim/vector/lane_math.hpp"
#include "sim/vector/lane_pair.hpp"
#include "uchosma/plants/car_model.hpp"
#include "uchosma/plants/helicopter_model.hpp"
#include "uchosma/plants/robot_arm_model.hpp"

namespace uchosma::lane_probe {

namespace L = sim_detail::lanes;

int width() { return L::W; }

void sin_cos(const double* x, double* s, double* c) {
  const L::SinCos r = L::sin_cos(L::load(x));
  L::store(s, r.s);
  L::store(c, r.c);
}

void cbrt_positive(const double* x, double* r) { L::store(r, L::cbrt_positive(L::load(x))); }

void pow_positive(const double* x, double p, double* r) {
  L::store(r, L::pow_positive(L::load(x), p));
}

void sign(const double* x, double* r) { L::store(r, L::sign(L::load(x))); }

void signed_power(int kind, int n, double p, const double* x, double* r) {
  L::store(r, L::signed_power(kind, n, p, L::load(x)));
}

void std_max(const double* a, const double* b, double* r) {
  L::store(r, L::std_max(L::load(a), L::load(b)));
}

void nearbyint(const double* x, double* r) { L::store(r, xsimd::nearbyint(L::load(x))); }

namespace {
void load_rows(int r, const double* x, L::Vec* v) {
  for (int j = 0; j < r; ++j) v[j] = L::load(x + j * L::W);
}
}  // namespace

void nested_hosm_norm(const NestedHosmLaw& g, int i, const double* x, double* r) {
  L::Vec v[kNestedHosmLawOrder];
  load_rows(g.r, x, v);
  L::store(r, uchosma::nested_hosm_norm(g, i, v));
}

void nested_hosm_control(const NestedHosmLaw& g, const double* x, double* r) {
  L::Vec v[kNestedHosmLawOrder];
  load_rows(g.r, x, v);
  L::store(r, uchosma::nested_hosm_control(g, v));
}

namespace {

// The point of lane_kernels.cpp's chunk (implicit method), on lane type V, at column c of rows
// with stride `cap`.
template <class P, class V>
int point(const typename P::Params& pp, const UchosmaLaw& law, double h, const double* x,
          const double* z, const double* F, const double* d, int c, int cap, double* out) {
  constexpr int nx = P::nx, ne = P::ne, nu = P::nu, nl = P::nloops;
  const double tt[3] = {0.25, -0.5, 1.5};  // r, r', r'' (the arm reads them)
  V xs[nx], zs[2 * nl], Fs[nl], e[ne], vchain[nl], dz[2 * nl], sigma[nl], u0[nl], zn[2 * nl], u[nu], dx[nx],
      de[ne];
  for (int i = 0; i < nx; ++i) xs[i] = L::load_lanes<V>(x + i * cap + c);
  for (int j = 0; j < 2 * nl; ++j) zs[j] = L::load_lanes<V>(z + j * cap + c);
  for (int l = 0; l < nl; ++l) Fs[l] = L::load_lanes<V>(F + l * cap + c);
  const V ds[1] = {L::load_lanes<V>(d + c)};
  const auto local = P::local(pp, xs);
  P::chain(pp, tt, local, xs, e);
  for (int l = 0; l < nl; ++l) {
    UchosmaLoopModel::evaluate(law, e + P::loop_offset[l], zs + 2 * l, &vchain[l], dz + 2 * l, &sigma[l], &u0[l]);
    UchosmaLoopModel::implicit_step(law, h, zs + 2 * l, u0[l], sigma[l], Fs[l], &vchain[l], zn + 2 * l);
  }
  P::actuator(pp, tt, local, xs, vchain, u);
  P::rhs(pp, tt, local, xs, u, ds, dx);
  P::chain_rate(pp, tt, local, xs, dx, de);
  int row = 0;
  auto put = [&](const V* v, int n) {
    for (int i = 0; i < n; ++i) L::store_lanes(out + (row++) * cap + c, v[i]);
  };
  put(e, ne);
  put(vchain, nl);
  put(zn, 2 * nl);
  put(u, nu);
  put(dx, nx);
  put(de, ne);
  return row;
}

template <class P>
int point_both(const typename P::Params& pp, bool pair, const UchosmaLaw& law, double h, const double* x,
               const double* z, const double* F, const double* d, double* out) {
  const int cap = 2 * L::W;
  if (pair) return point<P, L::Vec2>(pp, law, h, x, z, F, d, 0, cap, out);
  point<P, L::Vec>(pp, law, h, x, z, F, d, 0, cap, out);
  return point<P, L::Vec>(pp, law, h, x, z, F, d, L::W, cap, out);
}

}  // namespace

int pair_point(int plant, bool pair, const UchosmaLaw& law, double h, const double* x, const double* z,
               const double* F, const double* d, double* out) {
  if (plant == 0) {
    RobotArmModel::Params p;
    p.J = 0.2857;
    p.gl_J = 2.8 / 0.2857;
    p.Jt = 0.3;
    p.gtl_Jt = 2.9 / 0.3;
    p.inv_Jt = 1.0 / p.Jt;
    return point_both<RobotArmModel>(p, pair, law, h, x, z, F, d, out);
  }
  if (plant == 1) {
    CarModel::Params p;
    p.V = 2.0;
    p.L = 0.5;
    p.a = 1.5;
    p.w = 0.7;
    p.c = 0.2;
    return point_both<CarModel>(p, pair, law, h, x, z, F, d, out);
  }
  HelicopterModel::Params p;
  p.Kpp = 0.2;
  p.Kyy = 0.07;
  p.Kpy = 0.007;
  p.Kyp = -0.02;
  p.Bp = 0.8;
  p.By = 0.3;
  p.Jp = 0.03;
  p.Jy = 0.04;
  p.G = 0.3;
  p.Cp = 0.02;
  p.Cy2 = 0.04;
  return point_both<HelicopterModel>(p, pair, law, h, x, z, F, d, out);
}

}  // namespace uchosma::lane_probe
