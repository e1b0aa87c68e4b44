#pragma once
// The SIMD step of the vector engine (vector_engine.hpp): one grid point of every lane of a block,
// W lanes per instruction (W = 8 with AVX-512, 4 with AVX2), for a plant's lane model and a law's
// lane model (LanePlant, LaneLaw): the same templates the scalar engines run on doubles
// (plants/robot_arm_model.hpp, plants/car_model.hpp, plants/helicopter_model.hpp,
// plants/chain_model.hpp, plants/state_space_model.hpp,
// controllers/uchosma_loop.hpp, controllers/comparison_laws.hpp), here
// instantiated for the lane type. Explicit Euler, or the implicit super-twisting step
// (docs/theory.md §11), as FixedStepLane::step does, in the same order of operations; or
// `sampled` (run_sampled, docs/theory.md §11): SampledKernel is its grid point, Rk4Kernel one RK4
// substep of the plant with the input held, ExactKernel a chain's closed form between two grid
// points (the propagators' arithmetic is sim/sampled_steps.hpp, shared with run_sampled).
//
// Plain-data interface only: lane_kernels.cpp is the one file compiled with the SIMD ISA flags
// (UCHOSMA_SIMD in lib/CMakeLists.txt), and nothing that other files also compile (std::string,
// std::vector, the plant classes, inline functions on doubles) may be instantiated in it, or the
// linker could pick an AVX-512 copy of an inline function for code that runs on any CPU. So the
// row layout (RowMap) is computed by the driver, and the models' parameters come as pointers to
// their plain Params structs.
//
// Layout: `soa` holds RowMap::rows rows of `cap` doubles (cap a multiple of W); column i is lane
// i. The kernel computes, for the first n columns (rounded up to W: the columns past n are
// scratch), at grid time t:
//   e = chain(x);  the law → v_chain, z', σ, u0;  [implicit: F along the flow with the explicit
//   input, then the law's implicit step → v_chain, z_next];  u = actuator(v_chain), saturated;
//   ok = x bounded, z and u finite;  x' = rhs(x, u, d);  F = e_n' − v_chain (explicit, when
//   need_F);  the metrics (metrics_point.hpp), updated only where ok.
// It does not advance the state (advance does, after the driver has looked at the point). Every
// operation is lane-wise (selects, no branch on a neighbour's value), so a lane's result does not
// depend on which other lanes share its block or its column. Against the scalar engine a lane
// differs only by the vector sin/cos/tan, ∛ and pow (lane_math.hpp: within an ulp per call).

namespace uchosma::sim_detail::lanes {

constexpr int kMaxLoops = 4;
constexpr int kMaxInputs = 4;

/// Row indices of the block's structure of arrays (filled by the driver).
struct RowMap {
  int nx = 0, ne = 0, nz = 0, nu = 0, nloops = 0;  ///< nz: all loops' internal states
  int x = 0, z = 0, e = 0, u = 0, dx = 0;
  int F = 0, sigma = 0;  ///< nloops rows each
  int zn = 0;     ///< z' (explicit) or z_{k+1} (implicit), nz rows
  int d = 0;      ///< d(t, x) per lane, when it depends on x
  int ok = 0;     ///< 1 where the point is finite and bounded, else 0
  int m = 0;      ///< 8 metric rows: MetricLanes' fields in declaration order
  int uprev = 0;  ///< nu rows: the previous point's inputs
  int vchain = 0; ///< nloops rows: `sampled`'s held chain inputs (zn holds z_next, u the held u)
  int rows = 0;
};

struct StepInput {
  double t = 0, h = 0;
  double h_implicit = 0;          ///< the implicit step's length (the last step's at the last point)
  double eps = 0, divergence_limit = 0;
  double u_limit[kMaxInputs] = {}; ///< per input; 0 = no saturation
  double tt[8] = {};              ///< the plant's time-only terms at t
  double d = 0;                   ///< d(t) when it does not depend on x
  bool d_per_lane = false;        ///< read d from row d instead
  bool need_F = false;            ///< compute F and the disturbance-estimate error
  bool have_prev = false;         ///< a previous point was observed (k > 0): total variation
  bool implicit = false;          ///< the implicit super-twisting step (else explicit Euler)
  /// Settling and the metrics count every loop, or only those with loop_measured[l] = 1 (then
  /// input l belongs to loop l: SimOptions::measured_loops).
  bool measure_all = true;
  char loop_measured[kMaxLoops] = {};
  // `sampled` only (SampledKernel):
  bool sample = false;          ///< the controller runs at this point
  double dt_next = 0;           ///< t_next − t: z_next = z + dt_next z'
  double quantum[kMaxLoops] = {};  ///< 2π / encoder_counts of loop l's e_1; 0 = not quantised
  /// σ of the true state with the controller's I (run_sampled): e[sigma_e[l]] − z[integral_z[l]]
  /// (LoopSlot's absolute indices; integral_z −1: no I; sigma_e −1: no σ, NaN).
  int sigma_e[kMaxLoops] = {-1, -1, -1, -1}, integral_z[kMaxLoops] = {-1, -1, -1, -1};
};

/// One RK4 substep [t, t + h] of the plant with the input (row u) held (run_sampled's
/// Rk4Propagator): the time-only terms and d at t, t + h/2, t + h.
struct Rk4Input {
  double t = 0, h = 0;
  double tt[3][8] = {};
  double d[3] = {};
  bool k1_is_dx = false;  ///< the substep starts at the point: k1 = row dx (its x' with the held u)
};

/// One grid point of columns [0, n); returns true when every one of them is ok. `plant` points
/// to the plant model's Params, `law` to an array of the law model's Params, one per loop.
using StepKernel = bool (*)(const void* plant, const void* law, const StepInput&, const RowMap&,
                            double* soa, int cap, int n);
/// x += h x' and z += h z' (explicit) or z = z_{k+1} (implicit) on columns [0, n).
using AdvanceKernel = void (*)(const RowMap&, double* soa, int cap, int n, double h, bool implicit);
/// `sampled`'s grid point (run_sampled's loop body up to the metrics) on columns [0, n): at a
/// sample, the law on the quantised e, the actuator and saturation → rows u, vchain (held) and
/// zn = z_next; then σ, x' with the held u, F and the metrics as StepKernel. Returns true when
/// every lane is ok.
using SampledKernel = StepKernel;
/// One RK4 substep of x on columns [0, n) (Rk4Input).
using Rk4Kernel = void (*)(const void* plant, const Rk4Input&, const RowMap&, double* soa, int cap, int n);

/// A chain plant whose x_n' depends on (t, u) only over [t0, t0 + tau] in closed form with the
/// input held (run_sampled's ExactChainPropagator): the time-only terms at the 5 Gauss–Legendre
/// nodes t0 + s_q.
struct ExactInput {
  double t0 = 0, tau = 0;
  double s[5] = {};  ///< the node offsets (exact_chain_nodes)
  double tt[5][8] = {};
};
using ExactKernel = void (*)(const void* plant, const ExactInput&, const RowMap&, double* soa, int cap, int n);

/// The kernels of one plant and law (null members when there are none; `exact` for chains only).
struct PairKernels {
  StepKernel step = nullptr;
  SampledKernel sampled = nullptr;
  Rk4Kernel rk4 = nullptr;
  ExactKernel exact = nullptr;
};

/// Plant and law kinds as ints (the values of LanePlant::Kind and LaneLaw::Kind, checked by the
/// driver), so this header needs neither the plant nor the controller classes.
/// A chain of order n (ChainModel<n>, n = kMinLaneChainOrder..kMaxLaneChainOrder) is kChain1 + n − 1,
/// a state_space plant of relative degree r (StateSpaceModel<r>, r = 1..kMaxLaneStateSpaceStates)
/// kStateSpace1 + r − 1.
enum PlantKindId : int { kRobotArm = 1, kCar = 2, kHelicopter = 3, kChain1 = 11, kStateSpace1 = 21 };
enum LawKindId : int {
  kUchosma = 1, kNominal = 2, kLinear = 3, kTwisting = 4, kCtsmc = 5, kHostc = 6, kNestedHosm = 7,
  kQuasiContinuous = 8, kSuperTwisting = 9
};

/// The kernels for a plant and a law, null when the build has no SIMD path or the pair has
/// no kernel. The caller checks that the CPU runs the ISA first (cpu_runs_simd_kernels).
PairKernels pair_kernels(int plant_kind, int law_kind);
AdvanceKernel advance_kernel();
int lane_width();

}  // namespace uchosma::sim_detail::lanes
