#pragma once
// The registry's entries, each defined beside its law (lib/src/controllers/<law>.cpp). Adding a
// law is adding its file and one line here and in registry.cpp's table.
#include <vector>

#include "uchosma/controllers/registry.hpp"

namespace uchosma::detail {

/// a_1..a_n of (s + r)^n = s^n + a_n s^{n−1} + … + a_1 (paper order): a_i = C(n, i−1) r^{n−i+1};
/// Hurwitz gains for the entries' example specs.
std::vector<double> binomial_coefficients(int n, double r);

}  // namespace uchosma::detail

namespace uchosma {

ControllerKindInfo uchosma_kind();
ControllerKindInfo uniform_sta_kind();
ControllerKindInfo sta_kind();
ControllerKindInfo bhat_bernstein_kind();
ControllerKindInfo twisting_kind();
ControllerKindInfo quasi_continuous_kind();
ControllerKindInfo nested_hosm_kind();
ControllerKindInfo ctsmc_kind();
ControllerKindInfo hostc_kind();
ControllerKindInfo linear_kind();

}  // namespace uchosma
