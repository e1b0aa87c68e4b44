#pragma once
// The vector engine: `euler` and `implicit` (docs/theory.md §11, as run_fixed_step) on a block of
// trajectories with W of them per SIMD instruction (lane_kernels.hpp), for every closed loop whose
// plant and law have lane models (Plant::lane_plant, Controller::lane_law): the same templates the
// scalar engine runs on doubles. Today, on every loop of the robot arm, the car or the helicopter
// (one law for all loops): UCHOSMA, Bhat–Bernstein's law, and the comparison laws linear,
// twisting, ctsmc, hostc, nested_hosm and quasi_continuous (controllers/comparison_laws.hpp) where
// the loop's order is one they support (docs/theory.md §11), on chain plants of order 1..6
// whose f, g, d compile (ChainModel, expr/codegen.hpp) and on state_space plants of relative
// degree 1..4 with at most 4 states whose normal form compiles (StateSpaceModel, the state padded
// to 4 rows), with the same laws where the order fits, and on first-order loops of those also the
// super-twisting laws uniform_sta and sta (SuperTwistingLoopModel, with their augmented
// coordinate z2 = v + F, paper eq. 5). `sampled` (run_sampled's steps, docs/theory.md §11: RK4 or
// the chains' closed form between the samples) runs on the same loops, except plants with a d
// that depends on the state outside compiled code (it would be needed at every RK4 stage). Everything else — `sampled` with CVODE, chain plants of higher order,
// state_space plants of N > 4, expressions outside the compiled grammar — runs on the scalar
// engine (fixed_step.cpp, sampled.cpp).
//
// It is the engine for those loops whether the block has one lane (simulate) or many
// (simulate_batch), so a job's result does not depend on the blocking or the thread count, and
// a batch job equals its lone run to the bit. Against the scalar engine a lane differs only by
// the vector sin/cos/tan, ∛ and pow (within an ulp per call, tan a few); tests/sim/vector_engine_test.cpp
// bounds the effect on trajectories and metrics.
//
// The driver (vector_engine.cpp) keeps the lanes' state in rows of a structure of arrays, one
// column per running lane; a lane that ends (settled or not at T, diverged, work limit, an
// exception from its disturbance expression) is finished and its column is filled by the last
// running one, so no work is done for a job after its outcome is known.
#include <exception>
#include <memory>
#include <vector>

#include "sim/engine.hpp"

namespace uchosma::sim_detail {

/// The lane models of a closed loop the vector engine runs (vector_engine.cpp): the plant's
/// (Plant::lane_plant), every loop's law (Controller::lane_law) and the kernel for the pair.
struct VectorModels;

/// The lane models when the vector engine runs this closed loop under `opt`: method euler,
/// implicit or sampled (not CVODE, no state-dependent d outside compiled code), opt.vector_lanes, no augmented coordinates, a plant and laws with a lane kernel
/// whose dimensions agree with the layout, a build with the SIMD kernels and a CPU that runs
/// their instruction set. Null otherwise. make_layout stores it in Layout::vector.
std::shared_ptr<const VectorModels> resolve_vector_models(const Layout& L, const SimOptions& opt);

/// True when the build has the SIMD kernels (lane_kernels.hpp, sigma_lanes.hpp) and this CPU runs
/// their instruction set.
bool cpu_runs_simd_kernels();

/// True when the vector engine runs this layout (Layout::vector is set).
inline bool vector_engine_applies(const Layout& L) { return L.vector != nullptr; }

/// How the batch engine should block jobs for this closed loop: at most `max_lanes` per block
/// (larger for the vector engine: the time-only terms are shared by more trajectories), in
/// multiples of `multiple` lanes (the vector width: a block of 3 lanes costs what one of 8 does).
struct BlockShape {
  std::size_t max_lanes = 8, multiple = 1;
};
BlockShape preferred_block_shape(const Layout& L);

/// As run_fixed_step_block (or run_sampled, lane by lane, for `sampled`) for a closed loop where
/// vector_engine_applies.
void run_vector_block(const Layout& L, const std::vector<const double*>& ics,
                      const SimOptions& opt, bool implicit, SimResult* const* results,
                      std::exception_ptr* errors);

/// One run as a block of one lane (run_fixed_step, run_sampled where vector_engine_applies): its
/// result, or its error rethrown.
SimResult run_vector_lone(const Layout& L, const std::vector<double>& ic, const SimOptions& opt, bool implicit);

}  // namespace uchosma::sim_detail
