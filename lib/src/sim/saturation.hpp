#pragma once
// Actuator saturation (`[simulation] u_limit`), written once over the scalar type for the scalar
// and the vector engines: an input clamped to ±limit where limit > 0 (0 = none), as std::clamp
// does it (NaN stays NaN, so a non-finite input still ends the run as diverged).
#include "uchosma/math/scalar_ops.hpp"

namespace uchosma::sim_detail {

template <class T>
T saturate_input(const T& u, double limit) {
  if (!(limit > 0.0)) return u;
  using Ops = ScalarOps<T>;
  const T lo(-limit), hi(limit);
  return Ops::select(u < lo, lo, Ops::select(hi < u, hi, u));
}

}  // namespace uchosma::sim_detail
