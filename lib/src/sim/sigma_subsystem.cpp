// run_sigma_subsystem (uchosma/sim/sigma_subsystem.hpp): the lane path when the build and the
// CPU have it, else the same template on doubles.
#include "uchosma/sim/sigma_subsystem.hpp"

#include "sim/vector/sigma_lanes.hpp"
#include "sim/vector/vector_engine.hpp"
#include "sim/vector/lane_kernels.hpp"

namespace uchosma {

SigmaEngine run_sigma_subsystem(const SigmaSubsystem& s, const double* sigma0, const double* xi0,
                                std::size_t n, SigmaOutcome* out, bool vector) {
  const sim_detail::lanes::SigmaKernel kernel =
      vector && sim_detail::cpu_runs_simd_kernels() ? sim_detail::lanes::sigma_kernel() : nullptr;
  SigmaEngine engine = SigmaEngine::lanes;
  if (kernel != nullptr) {
    kernel(s, sigma0, xi0, n, out);
  } else {
    engine = SigmaEngine::scalar;
    for (std::size_t i = 0; i < n; ++i) {
      SigmaState<double> st = sigma_initial_state(sigma0[i], xi0[i]);
      bool running = true;
      while (running) running = sigma_subsystem_step(s, &st, running);
      out[i].steps = st.k;
      out[i].since = st.since;
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    out[i].converged = out[i].since >= 0.0 && out[i].steps - out[i].since >= s.dwell_steps;
  return engine;
}

int sigma_lane_width() {
  return sim_detail::cpu_runs_simd_kernels() && sim_detail::lanes::sigma_kernel() != nullptr
             ? sim_detail::lanes::lane_width()
             : 1;
}

}  // namespace uchosma
