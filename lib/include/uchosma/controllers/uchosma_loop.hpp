#pragma once
// UCHOSMA on one loop of order n, written once over the scalar type (math/scalar_ops.hpp) for
// every engine (paper Sec. 3, docs/theory.md §3–§4, §11). Internal state z = (I, v):
//   u0 = nominal_law(e)                       (eq. 9)
//   σ  = e_n − I,   I' = u0                   (eq. 11)
//   v_chain = u0 − λ1 φ1(σ) + v,   v' = −λ2 φ2(σ)   (eqs. 10, 12)
// The implicit step (docs/theory.md §11) updates (σ, v) by sta_implicit_step and I explicitly:
//   I_{k+1} = I_k + h u0(e_k).
// The disturbance estimate is −v (eq. 7).
#include <limits>

#include "uchosma/controllers/implicit_super_twisting.hpp"
#include "uchosma/controllers/super_twisting_law.hpp"
#include "uchosma/controllers/uchosma_law.hpp"

namespace uchosma {

/// UCHOSMA's gains as plain data (UchosmaGains::law()).
struct UchosmaLaw {
  NominalLaw nominal;
  StaLaw sta;
};

struct UchosmaLoopModel {
  using Params = UchosmaLaw;
  static constexpr int nz = 2;          ///< (I, v)
  static constexpr bool has_sta = true;  ///< σ, the implicit step and the estimate −v

  /// The explicit law at (e, z): the chain input, z', σ and u0.
  template <class T>
  static void evaluate(const UchosmaLaw& g, const T* e, const T* z, T* vchain, T* dz, T* sigma,
                       T* u0) {
    const T nominal = nominal_law(g.nominal, e);
    const T sg = e[g.nominal.n - 1] - z[0];
    T p1, p2;
    sta_phis(g.sta, sg, &p1, &p2);
    *vchain = nominal - T(g.sta.lambda1) * p1 + z[1];
    dz[0] = nominal;
    dz[1] = T(-g.sta.lambda2) * p2;
    *sigma = sg;
    *u0 = nominal;
  }

  /// One implicit step of length h > 0 from (e, z) with the explicit point's u0 and σ and the
  /// lumped disturbance F along the flow with the explicit input: the chain input to apply and
  /// the next internal state.
  template <class T>
  static void implicit_step(const UchosmaLaw& g, double h, const T* z, const T& u0, const T& sigma,
                            const T& F, T* vchain, T* z_next) {
    sta_implicit_step(g.sta, h, sigma, z[1], F, u0, vchain, &z_next[1]);
    z_next[0] = z[0] + T(h) * u0;
  }

  template <class T>
  static T disturbance_estimate(const T* z) {
    return -z[1];
  }
};

/// What the loop models of laws without a super-twisting part share: σ is NaN and u0 is 0 (as
/// Controller::evaluate gives them), no σ or estimate is measured, and `implicit` is explicit
/// Euler: the implicit step leaves the chain input and z + h z' as they are.
struct WithoutSuperTwisting {
  static constexpr bool has_sta = false;
  template <class T>
  static void no_split(T* sigma, T* u0) {
    *sigma = T(std::numeric_limits<double>::quiet_NaN());
    *u0 = T(0.0);
  }
  template <class P, class T>
  static void implicit_step(const P&, double, const T*, const T&, const T&, const T&, T*, T*) {}
};

/// The nominal law alone, u = u0(e), no internal state (Bhat–Bernstein's law, paper eq. 23:
/// NominalLaw with η = 0).
struct NominalLoopModel : WithoutSuperTwisting {
  using Params = NominalLaw;
  static constexpr int nz = 0;

  template <class T>
  static void evaluate(const NominalLaw& g, const T* e, const T*, T* vchain, T*, T* sigma, T* u0) {
    *vchain = nominal_law(g, e);
    no_split(sigma, u0);
  }
  template <class T>
  static T disturbance_estimate(const T*) {
    return T(0.0);
  }
};

}  // namespace uchosma
