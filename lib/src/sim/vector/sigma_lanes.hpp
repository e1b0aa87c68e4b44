#pragma once
// The lane path of run_sigma_subsystem (uchosma/sim/sigma_subsystem.hpp): sigma_subsystem_step on
// SIMD lanes, in sigma_lanes.cpp, compiled with the vector engine's instruction set (the rules of
// lane_kernels.hpp: plain data across the interface, nothing on doubles instantiated there).
#include <cstddef>

#include "uchosma/sim/sigma_subsystem.hpp"

namespace uchosma::sim_detail::lanes {

/// Runs the points [0, n) and fills out[i].steps and out[i].since (not `converged`).
using SigmaKernel = void (*)(const SigmaSubsystem& s, const double* sigma0, const double* xi0,
                             std::size_t n, SigmaOutcome* out);

/// The kernel, or nullptr when the build has no SIMD path. The caller checks that the CPU runs
/// the ISA first (cpu_runs_simd_kernels).
SigmaKernel sigma_kernel();

}  // namespace uchosma::sim_detail::lanes
