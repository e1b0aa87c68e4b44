#pragma once
// The SIMD step of the vector Euler engine (vector_euler.hpp): one explicit Euler grid point of
// every lane of a block, W lanes per instruction (W = 8 with AVX-512, 4 with AVX2), for the
// closed loops that matter for throughput: UCHOSMA (the engine's fast split, one loop) on the
// robot arm (robot_arm.hpp) or the car (car.hpp).
//
// Plain-data interface only: lane_kernels.cpp is the one file compiled with the SIMD ISA flags
// (UCHOSMA_SIMD in lib/CMakeLists.txt), and nothing that other files also compile (std::string,
// std::vector, the plant classes) may be instantiated in it, or the linker could pick an
// AVX-512 copy of an inline function for code that runs on any CPU.
//
// Layout: `soa` holds kRows rows of `cap` doubles (cap a multiple of W); column i is lane i.
// The kernel computes, for the first n columns (rounded up to W: the columns past n are scratch),
// at grid time t with step h, the same quantities as FixedStepLane::step in the same order of
// floating-point operations, except that cos/sin/tan, ∛ and std::pow are vector versions
// (lane_math.hpp) whose results differ from glibc's by a few ulps:
//   e = chain_from_state(t, x);  the law (u0, σ, φ1, φ2) → v_chain, I', v';
//   u = actuator_from_chain(t, x, v_chain), saturated;  ok = x bounded, z and u finite;
//   dx = rhs(t, x, u);  F = e_n' − v_chain (when need_F);  the metrics of MetricsAccumulator,
//   updated only where ok.
// It does not advance the state (advance_lanes does, after the driver has looked at the point).
// Every operation is lane-wise (selects, no branch on a neighbour's value), so a lane's result
// does not depend on which other lanes share its block or its column.

namespace uchosma::sim_detail::lanes {

enum Row : int {
  kX0, kX1, kX2, kX3,        // physical state x (robot arm: 2, car: 4)
  kI, kV,                    // UCHOSMA's internal state z = (I, v)
  kE0, kE1, kE2,             // chain coordinates e
  kU, kF, kSigma,            // actuator input, lumped disturbance, σ
  kDx0, kDx1, kDx2, kDx3,    // x'
  kDI, kDV,                  // I', v'
  kD,                        // d(t, x) per lane, filled by the driver when d depends on x
  kOk,                       // 1 where the point is finite and bounded, else 0
  // metrics (MetricSums per lane; flags as 0/1)
  kPeakU, kTv, kIu2, kItae, kCandidateTs, kSupSigma, kSupDist, kUPrev, kLastInside,
  kRows
};

constexpr int kMaxOrder = 3;

/// ⌈x⌋^p with the kind of SignedPowerForm (uchosma_law.hpp): the enumerator's value.
struct PowerForm {
  int kind = 0;
  int n = 1;       ///< the integer for Kind::integer
  double p = 1.0;  ///< the exponent (Kind::general, and the x ≥ 1e150 branches)
};

/// UCHOSMA on one loop: nominal law (eq. 9) and super-twisting part (eqs. 10, 12).
struct LawParams {
  int n = 0;
  double k[kMaxOrder] = {}, eta[kMaxOrder] = {};
  PowerForm p[kMaxOrder], q[kMaxOrder];
  double lambda1 = 0, lambda2 = 0, mu1 = 1, mu2 = 0;
  bool corrected = true;
};

enum class PlantKind { robot_arm, car };

struct PlantParams {
  PlantKind kind = PlantKind::robot_arm;
  // robot arm: u = J (v + gl_J cos x1 + r''),  x2' = −gtl_Jt cos x1 + u / Jt + d
  double J = 1, gl_J = 0, Jt = 1, gtl_Jt = 0;
  // car: V, L, path a sin(w X) + c; d matched in the chain (θ' = u + d/g1) or on θ' directly
  double V = 1, L = 1, a = 0, w = 0, c = 0;
  bool chain_channel = true;
};

struct StepInput {
  double t = 0, h = 0;
  double eps = 0, divergence_limit = 0;
  double u_limit = 0;             ///< 0 = no saturation
  double r0 = 0, r1 = 0, r2 = 0;  ///< robot arm reference r, r', r'' at t (0 without one)
  double d = 0;                   ///< d(t) when it does not depend on x
  bool d_per_lane = false;        ///< read d from row kD instead
  bool need_F = false;            ///< compute F and the disturbance-estimate error
  bool have_prev = false;         ///< a previous point was observed (k > 0): total variation
};

/// One grid point of columns [0, n); returns true when every one of them is ok.
using StepKernel = bool (*)(const LawParams&, const PlantParams&, const StepInput&, double* soa,
                            int cap, int n);
/// x += h x', I += h I', v += h v' on columns [0, n) (nx state rows).
using AdvanceKernel = void (*)(double* soa, int cap, int n, int nx, double h);

/// The kernels compiled into this build, or nullptr when the build has no SIMD path; the lane
/// width W (cap must be a multiple of it). The caller checks that the CPU runs the ISA first
/// (cpu_runs_simd_kernels).
StepKernel step_kernel();
AdvanceKernel advance_kernel();
int lane_width();

}  // namespace uchosma::sim_detail::lanes
