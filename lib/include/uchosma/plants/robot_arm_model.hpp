#pragma once
// The robot arm's equations (robot_arm.hpp, paper eq. 27) written once over the scalar type
// (math/scalar_ops.hpp) for every engine. Time-only terms come in `tt` (the reference r, r', r''
// at t: 0 without a reference), the disturbance d(t, x) in `d` (evaluated by the engine).
//   e  = (x1 − r, x2 − r')
//   u  = J (v + (g l / J) cos x1 + r'')               (nominal J, l)
//   x' = (x2, −(g l_t / J_t) cos x1 + u / J_t + d)    (true J_t, l_t; u times 1/J_t)
//   e' = (x1' − r', x2' − r'')
#include "uchosma/math/scalar_ops.hpp"

namespace uchosma {

struct RobotArmModel {
  static constexpr int nx = 2, ne = 2, nu = 1, nd = 1, n_time = 3, nloops = 1;
  static constexpr int loop_order[nloops] = {2};
  static constexpr int loop_offset[nloops] = {0};

  /// Plain numbers from RobotArmParams.
  struct Params {
    double J = 1, gl_J = 0;    ///< nominal J and g l / J
    double Jt = 1, gtl_Jt = 0; ///< true J_t and g l_t / J_t
    double inv_Jt = 1;         ///< 1 / J_t (a product, not a division, on every step's chain)
  };
  /// What the state gives every equation at one point: cos x1.
  template <class T>
  struct Local {
    T c;
  };

  template <class T>
  static Local<T> local(const Params&, const T* x) {
    return {ScalarOps<T>::cos(x[0])};
  }
  template <class T>
  static void chain(const Params&, const double* tt, const Local<T>&, const T* x, T* e) {
    e[0] = x[0] - T(tt[0]);
    e[1] = x[1] - T(tt[1]);
  }
  template <class T>
  static void actuator(const Params& p, const double* tt, const Local<T>& l, const T*, const T* v,
                       T* u) {
    u[0] = T(p.J) * (v[0] + T(p.gl_J) * l.c + T(tt[2]));
  }
  template <class T>
  static void rhs(const Params& p, const double*, const Local<T>& l, const T* x, const T* u,
                  const T* d, T* dx) {
    dx[0] = x[1];
    dx[1] = T(-p.gtl_Jt) * l.c + u[0] * T(p.inv_Jt) + d[0];
  }
  template <class T>
  static void chain_rate(const Params&, const double* tt, const Local<T>&, const T*, const T* dx,
                         T* de) {
    de[0] = dx[0] - T(tt[1]);
    de[1] = dx[1] - T(tt[2]);
  }
};

}  // namespace uchosma
