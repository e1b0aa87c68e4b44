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

/// The super-twisting laws on a first-order loop alone (controllers/super_twisting.hpp: kinds
/// uniform_sta and sta, paper eqs. 2–3), UCHOSMA's u_D with σ = e_1 and neither u0 nor I:
///   v_chain = −λ1 φ1(e_1) + v,   v' = −λ2 φ2(e_1),
/// the implicit step the same sta_implicit_step as UCHOSMA's (docs/theory.md §11) with u0 = 0,
/// and the estimate −v. Internal state z = (v). The loop's initial condition has the extra
/// coordinate z2 = v + F (paper eq. 5, Controller::augmented_dim), which also counts for
/// settling: `aug` = 1 with v at z[v_index].
struct SuperTwistingLoopModel {
  using Params = StaLaw;
  static constexpr int nz = 1;           ///< (v)
  static constexpr bool has_sta = true;  ///< σ = e_1, the implicit step and the estimate −v
  static constexpr int aug = 1, v_index = 0;

  template <class T>
  static void evaluate(const StaLaw& g, const T* e, const T* z, T* vchain, T* dz, T* sigma, T* u0) {
    T p1, p2;
    sta_phis(g, e[0], &p1, &p2);
    *vchain = T(-g.lambda1) * p1 + z[0];
    dz[0] = T(-g.lambda2) * p2;
    *sigma = e[0];
    *u0 = T(0.0);
  }

  template <class T>
  static void implicit_step(const StaLaw& g, double h, const T* z, const T& u0, const T& sigma,
                            const T& F, T* vchain, T* z_next) {
    sta_implicit_step(g, h, sigma, z[0], F, u0, vchain, &z_next[0]);
  }

  template <class T>
  static T disturbance_estimate(const T* z) {
    return -z[0];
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
