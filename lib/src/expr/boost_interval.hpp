#pragma once
// The Boost.Interval type behind the interval enclosures (expr/interval.hpp, expr/interval_scalar.hpp):
// directed rounding for + − × ÷ and √, glibc's transcendental functions in the directed rounding
// modes widened by kTranscendentalUlps ulps each way (the margin of expr/interval.hpp).
#include <boost/numeric/interval.hpp>

#include <cmath>
#include <limits>

#include "uchosma/expr/interval.hpp"

namespace uchosma::expr::boost_interval {

namespace bi = boost::numeric;
namespace il = boost::numeric::interval_lib;
using I = bi::interval<double, il::policies<il::save_state<il::rounded_transc_std<double>>, il::checking_base<double>>>;

// The margin of kTranscendentalUlps ulps outward for the functions glibc evaluates.
inline I widen(const I& x) {
  double lo = x.lower(), hi = x.upper();
  for (int i = 0; i < kTranscendentalUlps; ++i) {
    lo = std::nextafter(lo, -std::numeric_limits<double>::infinity());
    hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
  }
  return I(lo, hi);
}

}  // namespace uchosma::expr::boost_interval
