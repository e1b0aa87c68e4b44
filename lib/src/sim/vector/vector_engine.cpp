// The vector engine's driver (vector_engine.hpp): lane bookkeeping, time-only terms, statuses,
// messages, recording and compaction around the SIMD step (lane_kernels.hpp). This file is
// compiled for the baseline instruction set; it calls the kernels only after
// cpu_runs_simd_kernels() has said the CPU runs them.
#include "sim/vector/vector_engine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "sim/sampled_steps.hpp"
#include "sim/vector/lane_kernels.hpp"
#include "uchosma/controllers/comparison_laws.hpp"
#include "uchosma/controllers/uchosma_loop.hpp"
#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/car_model.hpp"
#include "uchosma/plants/helicopter_model.hpp"
#include "uchosma/plants/robot_arm_model.hpp"

namespace uchosma::sim_detail {

bool cpu_runs_simd_kernels() {
#if defined(UCHOSMA_SIMD_KERNELS) && UCHOSMA_SIMD_LEVEL >= 4
  static const bool ok = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
                         __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return ok;
#elif defined(UCHOSMA_SIMD_KERNELS) && UCHOSMA_SIMD_LEVEL == 3
  static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return ok;
#else
  return false;
#endif
}

namespace {

static_assert(static_cast<int>(LanePlant::Kind::robot_arm) == lanes::kRobotArm);
static_assert(static_cast<int>(LanePlant::Kind::car) == lanes::kCar);
static_assert(static_cast<int>(LanePlant::Kind::helicopter) == lanes::kHelicopter);
static_assert(static_cast<int>(LaneLaw::Kind::uchosma) == lanes::kUchosma);
static_assert(static_cast<int>(LaneLaw::Kind::nominal) == lanes::kNominal);
static_assert(static_cast<int>(LaneLaw::Kind::linear) == lanes::kLinear);
static_assert(static_cast<int>(LaneLaw::Kind::twisting) == lanes::kTwisting);
static_assert(static_cast<int>(LaneLaw::Kind::ctsmc) == lanes::kCtsmc);
static_assert(static_cast<int>(LaneLaw::Kind::hostc) == lanes::kHostc);
static_assert(static_cast<int>(LaneLaw::Kind::nested_hosm) == lanes::kNestedHosm);
static_assert(static_cast<int>(LaneLaw::Kind::quasi_continuous) == lanes::kQuasiContinuous);
static_assert(static_cast<int>(LaneLaw::Kind::super_twisting) == lanes::kSuperTwisting);

/// Trajectories per block of the vector engine: eight AVX-512 vectors. The time-only terms (r,
/// r', r'', d) are read once per step for all of them (from their tables since those exist; when
/// they went through muparser at every step they were ~28 % of the arm's time at 32 lanes); the
/// block's rows (~30 × 64 doubles = 15 KB) stay in L1. 128 lanes was 8 % faster on one thread
/// but leaves too few blocks to balance two threads on a loaded machine.
constexpr std::size_t kVectorBlockLanes = 64;


// The dimensions of a plant's lane model (its Model's constants): one line per plant.
struct PlantDims {
  int nx = 0, ne = 0, nu = 0, n_time = 0, nloops = 0;
  const void* params = nullptr;
};

template <class Model>
PlantDims dims_of(const typename Model::Params& params) {
  return {Model::nx, Model::ne, Model::nu, Model::n_time, Model::nloops, &params};
}

PlantDims plant_dims(const LanePlant& p) {
  switch (p.kind) {
    case LanePlant::Kind::robot_arm: return dims_of<RobotArmModel>(p.robot_arm);
    case LanePlant::Kind::car: return dims_of<CarModel>(p.car);
    case LanePlant::Kind::helicopter: return dims_of<HelicopterModel>(p.helicopter);
    case LanePlant::Kind::chain:
      static_assert(kMinLaneChainOrder == 1 && kMaxLaneChainOrder == 6 && kMaxLaneStateSpaceStates == 4);
      if (p.chain_order == 1) return dims_of<ChainModel<1>>(p.chain);
      if (p.chain_order == 2) return dims_of<ChainModel<2>>(p.chain);
      if (p.chain_order == 3) return dims_of<ChainModel<3>>(p.chain);
      if (p.chain_order == 4) return dims_of<ChainModel<4>>(p.chain);
      if (p.chain_order == 5) return dims_of<ChainModel<5>>(p.chain);
      if (p.chain_order == 6) return dims_of<ChainModel<6>>(p.chain);
      break;
    case LanePlant::Kind::state_space:  // nx: the padded state (StateSpaceModel)
      if (p.chain_order == 1) return dims_of<StateSpaceModel<1>>(p.state_space);
      if (p.chain_order == 2) return dims_of<StateSpaceModel<2>>(p.state_space);
      if (p.chain_order == 3) return dims_of<StateSpaceModel<3>>(p.state_space);
      if (p.chain_order == 4) return dims_of<StateSpaceModel<4>>(p.state_space);
      break;
    case LanePlant::Kind::none: break;
  }
  return {};
}

// The laws of every loop, one kind for all (else kind none): the internal dimension per loop and
// the Params array the kernel reads. One line per law.
struct LoopLaws {
  LaneLaw::Kind kind = LaneLaw::Kind::none;
  int nz = 0;  ///< per loop
  bool has_sta = false;  ///< a super-twisting part: else `implicit` is explicit Euler
  int aug = 0, v_index = 0;  ///< per loop: extra initial-condition coordinates, z index of v
  std::vector<UchosmaLaw> uchosma;
  std::vector<NominalLaw> nominal;
  std::vector<LinearLaw> linear;
  std::vector<TwistingLaw> twisting;
  std::vector<CtsmcLaw> ctsmc;
  std::vector<HostcLaw> hostc;
  std::vector<NestedHosmLaw> nested_hosm;
  std::vector<QuasiContinuousLaw> quasi_continuous;
  std::vector<StaLaw> super_twisting;
  const void* params() const {
    if (kind == LaneLaw::Kind::uchosma) return uchosma.data();
    if (kind == LaneLaw::Kind::nominal) return nominal.data();
    if (kind == LaneLaw::Kind::linear) return linear.data();
    if (kind == LaneLaw::Kind::twisting) return twisting.data();
    if (kind == LaneLaw::Kind::ctsmc) return ctsmc.data();
    if (kind == LaneLaw::Kind::hostc) return hostc.data();
    if (kind == LaneLaw::Kind::nested_hosm) return nested_hosm.data();
    if (kind == LaneLaw::Kind::quasi_continuous) return quasi_continuous.data();
    if (kind == LaneLaw::Kind::super_twisting) return super_twisting.data();
    return nullptr;
  }
};

LoopLaws loop_laws(const Layout& L) {
  LoopLaws out;
  for (int l = 0; l < L.nloops; ++l) {
    const LaneLaw law = L.loops[static_cast<std::size_t>(l)].controller->lane_law();
    if (l > 0 && law.kind != out.kind) return {};
    out.kind = law.kind;
    if (law.kind == LaneLaw::Kind::uchosma) out.uchosma.push_back(law.uchosma);
    if (law.kind == LaneLaw::Kind::nominal) out.nominal.push_back(law.nominal);
    if (law.kind == LaneLaw::Kind::linear) out.linear.push_back(law.linear);
    if (law.kind == LaneLaw::Kind::twisting) out.twisting.push_back(law.twisting);
    if (law.kind == LaneLaw::Kind::ctsmc) out.ctsmc.push_back(law.ctsmc);
    if (law.kind == LaneLaw::Kind::hostc) out.hostc.push_back(law.hostc);
    if (law.kind == LaneLaw::Kind::nested_hosm) out.nested_hosm.push_back(law.nested_hosm);
    if (law.kind == LaneLaw::Kind::quasi_continuous) out.quasi_continuous.push_back(law.quasi_continuous);
    if (law.kind == LaneLaw::Kind::super_twisting) out.super_twisting.push_back(law.super_twisting);
  }
  auto model = [&out](auto m) {
    using M = decltype(m);
    out.nz = M::nz;
    out.has_sta = M::has_sta;
    if constexpr (requires { M::aug; }) {
      out.aug = M::aug;
      out.v_index = M::v_index;
    }
  };
  if (out.kind == LaneLaw::Kind::uchosma) model(UchosmaLoopModel{});
  if (out.kind == LaneLaw::Kind::nominal) model(NominalLoopModel{});
  if (out.kind == LaneLaw::Kind::linear) model(LinearLoopModel{});
  if (out.kind == LaneLaw::Kind::twisting) model(TwistingLoopModel{});
  if (out.kind == LaneLaw::Kind::ctsmc) model(CtsmcLoopModel{});
  if (out.kind == LaneLaw::Kind::hostc) model(HostcLoopModel{});
  if (out.kind == LaneLaw::Kind::nested_hosm) model(NestedHosmLoopModel{});
  if (out.kind == LaneLaw::Kind::quasi_continuous) model(QuasiContinuousLoopModel{});
  if (out.kind == LaneLaw::Kind::super_twisting) model(SuperTwistingLoopModel{});
  return out;
}

lanes::RowMap row_map(const PlantDims& p, int nz) {
  lanes::RowMap M;
  M.nx = p.nx;
  M.ne = p.ne;
  M.nz = nz;
  M.nu = p.nu;
  M.nloops = p.nloops;
  int r = 0;
  auto take = [&r](int n) {
    const int at = r;
    r += n;
    return at;
  };
  M.x = take(p.nx);
  M.z = take(nz);
  M.e = take(p.ne);
  M.u = take(p.nu);
  M.F = take(p.nloops);
  M.sigma = take(p.nloops);
  M.dx = take(p.nx);
  M.zn = take(nz);
  M.d = take(1);
  M.ok = take(1);
  M.m = take(8);
  M.uprev = take(p.nu);
  M.vchain = take(p.nloops);
  M.rows = r;
  return M;
}

// One job of the block: its result, recorder and outcome.
struct Job {
  SimResult r;
  TrajectoryRecorder rec;
  RateTracker rate;
  BoundsTracker bounds;
  bool running = false;
};

}  // namespace

struct VectorModels {
  LanePlant plant;
  LoopLaws laws;
  PlantDims dims;  ///< dims.params points into `plant`
  lanes::StepKernel step = nullptr;
  lanes::SampledKernel sampled = nullptr;
  lanes::Rk4Kernel rk4 = nullptr;
  lanes::ExactKernel exact = nullptr;  ///< set when `sampled` propagates the chain in closed form
  lanes::RowMap rows;
};

std::shared_ptr<const VectorModels> resolve_vector_models(const Layout& L, const SimOptions& opt) {
  const SimulationMethod m = opt.settings.method;
  // `sampled` with RK4 or the closed form between the samples, as run_sampled chooses; CVODE (an
  // independent check) stays on the scalar engine.
  const bool sampled = m == SimulationMethod::sampled;
  const bool closed_form = sampled && sampled_exactly_integrable(L, opt);
  if (sampled && !closed_form && opt.settings.plant_integrator != PlantIntegrator::rk4) return nullptr;
  if (!(m == SimulationMethod::euler || m == SimulationMethod::implicit || sampled) || !opt.vector_lanes ||
      !cpu_runs_simd_kernels())
    return nullptr;
  if (L.nloops > lanes::kMaxLoops || L.nu > lanes::kMaxInputs) return nullptr;
  auto v = std::make_shared<VectorModels>();
  v->plant = L.plant->lane_plant();
  v->laws = loop_laws(L);
  v->dims = plant_dims(v->plant);
  const bool chain = v->plant.kind == LanePlant::Kind::chain;
  const bool state_space = v->plant.kind == LanePlant::Kind::state_space;
  const int plant_id = chain         ? lanes::kChain1 + v->plant.chain_order - 1
                       : state_space ? lanes::kStateSpace1 + v->plant.chain_order - 1
                                     : static_cast<int>(v->plant.kind);
  const lanes::PairKernels kernels = lanes::pair_kernels(plant_id, static_cast<int>(v->laws.kind));
  v->step = kernels.step;
  v->sampled = kernels.sampled;
  v->rk4 = kernels.rk4;
  if (closed_form) v->exact = kernels.exact;
  if (!v->step || (closed_form && !v->exact)) return nullptr;
  // The RK4 stages would need a state-dependent d at every stage's state, lane by lane (the
  // driver evaluates it per lane at the grid points only): such plants run sampled on the scalar engine.
  if (sampled && v->plant.disturbance && v->plant.disturbance->depends_on_state()) return nullptr;
  // The models must agree with the layout (a plant class and its model written apart).
  const PlantDims& d = v->dims;
  // A state_space model's state is padded: its first L.nx rows are the plant's.
  const bool nx_fits = state_space ? d.nx >= L.nx && v->plant.state_space.n == L.nx : d.nx == L.nx;
  // The augmented coordinates (z_v + F, paper eq. 5): the kernel puts loop l's at e's end + l.
  bool aug_fits = v->laws.aug * L.nloops == L.n_aug;
  for (int l = 0; l < L.nloops && aug_fits; ++l) {
    const LoopSlot& s = L.loops[static_cast<std::size_t>(l)];
    aug_fits = s.aug == v->laws.aug && (s.aug == 0 || s.v_z == l * v->laws.nz + v->laws.v_index);
  }
  const bool agree = nx_fits && aug_fits && d.ne == L.ne && d.nu == L.nu && d.nloops == L.nloops &&
                     v->laws.nz * L.nloops == L.nz && (L.measure_all || L.nu == L.nloops) &&
                     static_cast<int>(v->plant.time_terms.size()) <= 8 &&
                     (v->plant.time_terms.empty() || static_cast<int>(v->plant.time_terms.size()) == d.n_time) &&
                     (!chain || v->plant.chain.fn.width == lanes::lane_width()) &&
                     (!state_space || v->plant.state_space.fn.width == lanes::lane_width());
  if (!agree) return nullptr;
  v->rows = row_map(d, v->laws.nz * L.nloops);
  return v;
}

namespace {

// `sampled`'s per-loop inputs of the kernel: the encoder quanta and σ's indices (run_sampled).
void set_sampled_inputs(const Layout& L, const SimOptions& opt, lanes::StepInput* in) {
  const std::vector<double>& counts = opt.settings.encoder_counts;
  for (int l = 0; l < L.nloops; ++l) {
    const LoopSlot& s = L.loops[static_cast<std::size_t>(l)];
    if (l < static_cast<int>(counts.size()) && counts[static_cast<std::size_t>(l)] > 0.0)
      in->quantum[l] = 2.0 * std::numbers::pi / counts[static_cast<std::size_t>(l)];
    in->sigma_e[l] = s.split ? s.sigma_e : -1;
    in->integral_z[l] = s.split ? s.integral_z : -1;
  }
}

}  // namespace

BlockShape preferred_block_shape(const Layout& L) {
  if (vector_engine_applies(L)) return {kVectorBlockLanes, static_cast<std::size_t>(lanes::lane_width())};
  return {8, 1};
}

SimResult run_vector_lone(const Layout& L, const std::vector<double>& ic, const SimOptions& opt, bool implicit) {
  SimResult r;
  SimResult* slot = &r;
  std::exception_ptr error;
  run_vector_block(L, {ic.data()}, opt, implicit, &slot, &error);
  if (error) std::rethrow_exception(error);
  return r;
}

void run_vector_block(const Layout& L, const std::vector<const double*>& ics,
                      const SimOptions& opt, bool implicit, SimResult* const* results,
                      std::exception_ptr* errors) {
  const VectorModels& models = *L.vector;
  const LanePlant& plant = models.plant;
  const LoopLaws& laws = models.laws;
  const PlantDims& dims = models.dims;
  const lanes::StepKernel step = models.step;
  const lanes::AdvanceKernel advance = lanes::advance_kernel();
  const lanes::RowMap& M = models.rows;
  const bool sampled = opt.settings.method == SimulationMethod::sampled;  // run_sampled on lanes
  const SampledGrid sgrid = sampled ? sampled_grid(opt) : SampledGrid{1, TimeGrid(opt.horizon, opt.settings.step)};
  const TimeGrid& grid = sgrid.grid;
  const int nx = L.nx, ne = L.ne, nz = L.nz, nu = L.nu, W = lanes::lane_width();
  const std::size_t n = ics.size();
  // A multiple of 2W: the kernels may run two chunks per pass (sim/vector/lane_pair.hpp).
  const int cap = std::max(2 * W, static_cast<int>((n + 2 * W - 1) / (2 * W)) * 2 * W);
  std::vector<double> soa(static_cast<std::size_t>(M.rows) * cap, 0.0);
  auto at = [&](int row, int col) -> double& { return soa[static_cast<std::size_t>(row) * cap + col]; };

  std::vector<Job> jobs;
  jobs.reserve(n);
  std::vector<int> col_job;  // running lanes: column → job
  std::vector<double> x(static_cast<std::size_t>(nx)), z(static_cast<std::size_t>(nz));
  for (std::size_t i = 0; i < n; ++i) {
    jobs.push_back({SimResult{}, TrajectoryRecorder(L, opt, grid.h), RateTracker(L), BoundsTracker(L, opt), false});
    try {
      initial_state(L, ics[i], x.data(), z.data());
    } catch (...) {
      errors[i] = std::current_exception();
      continue;
    }
    const int col = static_cast<int>(col_job.size());
    for (int j = 0; j < nx; ++j) at(M.x + j, col) = x[j];
    for (int j = 0; j < nz; ++j) at(M.z + j, col) = z[j];
    jobs[i].running = true;
    col_job.push_back(static_cast<int>(i));
  }

  lanes::StepInput in;
  in.eps = opt.eps;
  in.divergence_limit = opt.divergence_limit;
  for (int j = 0; j < std::min<int>(nu, static_cast<int>(opt.settings.u_limit.size())); ++j)
    in.u_limit[j] = opt.settings.u_limit[static_cast<std::size_t>(j)];
  in.need_F = L.need_disturbance;
  // Without a super-twisting part `implicit` is explicit Euler (as FixedStepLane): z += h z'.
  implicit = implicit && models.laws.has_sta;
  in.implicit = implicit;
  in.measure_all = L.measure_all;
  for (int l = 0; l < std::min(L.nloops, lanes::kMaxLoops) && !L.measure_all; ++l)
    in.loop_measured[l] = L.loop_measured[static_cast<std::size_t>(l)];
  const Expression* d_expr = plant.disturbance;
  in.d_per_lane = d_expr && d_expr->depends_on_state();
  // The time-only terms' tables on this grid (Expression::time_table), shared by every block and
  // run on it; null where there is none (then, and from where a table ends, at_time directly).
  prepare_time_tables(*L.plant, grid);
  std::shared_ptr<const TimeTable> tt_table[8], d_table;
  for (std::size_t j = 0; j < plant.time_terms.size(); ++j) tt_table[j] = plant.time_terms[j]->time_table(grid);
  if (d_expr && !in.d_per_lane) d_table = d_expr->time_table(grid);
  auto time_term = [](const std::shared_ptr<const TimeTable>& table, const Expression& e, long long k, double t) {
    double v;
    return table && table->get(k, &v) ? v : e.at_time(t);
  };
  const bool recording = opt.record_trajectory;
  if (sampled) set_sampled_inputs(L, opt, &in);

  // Lane values at the current point, for messages and the recorder.
  auto gather = [&](int col, double* xs, double* zs, double* es) {
    for (int j = 0; j < nx; ++j) xs[j] = at(M.x + j, col);
    for (int j = 0; j < nz; ++j) zs[j] = at(M.z + j, col);
    if (es)
      for (int j = 0; j < ne; ++j) es[j] = at(M.e + j, col);
  };
  auto finish = [&](int col, long long k, bool reached_end) {
    Job& job = jobs[static_cast<std::size_t>(col_job[col])];
    job.r.engine = SimEngine::vector_lanes;
    job.r.steps = k;
    job.r.t_end = grid.t(k);
    MetricSums m;
    m.last_inside = at(M.m + 0, col) != 0.0;
    m.candidate_ts = at(M.m + 1, col);
    m.sup_sigma = at(M.m + 2, col);
    m.sup_dist = at(M.m + 3, col);
    m.peak_u = at(M.m + 4, col);
    m.tv = at(M.m + 5, col);
    m.iu2 = at(M.m + 6, col);
    m.itae = at(M.m + 7, col);
    finish_metrics(m, &job.r, reached_end, opt.effective_dwell());
    job.rec.finish(&job.r);
    job.rate.finish(&job.r);
    job.bounds.finish(&job.r);
    job.running = false;
    *results[col_job[col]] = std::move(job.r);
  };
  // Removes the lanes whose `ended` flag is set, moving the last running lane into each hole.
  std::vector<char> ended;
  auto compact = [&]() {
    for (int col = static_cast<int>(col_job.size()) - 1; col >= 0; --col) {
      if (!ended[static_cast<std::size_t>(col)]) continue;
      const int last = static_cast<int>(col_job.size()) - 1;
      if (col != last) {
        for (int row = 0; row < M.rows; ++row) at(row, col) = at(row, last);
        col_job[static_cast<std::size_t>(col)] = col_job.back();
      }
      col_job.pop_back();
    }
  };

  // sup |dF/dt| (RateTracker) after each step kernel, from the lanes' x and dx. A rate of t alone
  // is evaluated once per step (its ∂F/∂t read from its table, prepare_time_tables): the lanes run
  // in lockstep from t = 0, so each lane's sup is the block's up to its end, and the lanes are
  // visited only when that sup grows.
  const bool rate_time_only = L.track_rate && L.plant->lumped_rate_time_only();
  double block_rate = -1.0;
  std::vector<double> dxs(static_cast<std::size_t>(nx));
  auto track_rates = [&](double t, int active, bool all_ok) {
    auto lane_ok = [&](int col) { return !ended[static_cast<std::size_t>(col)] && (all_ok || at(M.ok, col) != 0.0); };
    if (rate_time_only) {
      double dF = 0.0;
      L.plant->lumped_rate(t, x.data(), dxs.data(), &dF);
      if (!(std::abs(dF) > block_rate)) return;
      block_rate = std::abs(dF);
      for (int col = 0; col < active; ++col)
        if (lane_ok(col)) {
          gather(col, x.data(), z.data(), nullptr);
          jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])].rate.observe(t, x.data(), dF);
        }
      return;
    }
    for (int col = 0; col < active; ++col) {
      if (!lane_ok(col)) continue;
      gather(col, x.data(), z.data(), nullptr);
      for (int j = 0; j < nx; ++j) dxs[static_cast<std::size_t>(j)] = at(M.dx + j, col);
      double dF = 0.0;
      L.plant->lumped_rate(t, x.data(), dxs.data(), &dF);
      jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])].rate.observe(t, x.data(), dF);
    }
  };

  // A time-only term threw (inside the caller's catch): the first n lanes end with its error.
  auto fail_every_lane = [&](int n_lanes) {
    const std::exception_ptr error = std::current_exception();
    for (int col = 0; col < n_lanes; ++col) {
      errors[col_job[static_cast<std::size_t>(col)]] = error;
      jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])].running = false;
    }
  };

  // `sampled`: x from t_k to t_{k+1} by RK4 with the held input (run_sampled's Rk4Propagator), the
  // time-only terms at every stage's time; then z = z_next where the sample period ends. False
  // (every lane's error set) when a time-only term throws.
  auto advance_sampled = [&](long long k, int lanes_n) {
    const double t0 = grid.t(k), span = grid.t(k + 1) - t0;
    if (models.exact) {  // the closed form (ExactChainPropagator), time-only terms at the nodes
      lanes::ExactInput ex;
      ex.t0 = t0;
      ex.tau = span;
      exact_chain_nodes(span, ex.s);
      try {
        for (int q = 0; q < 5; ++q)
          for (std::size_t j = 0; j < plant.time_terms.size(); ++j) ex.tt[q][j] = plant.time_terms[j]->at_time(t0 + ex.s[q]);
      } catch (...) {
        fail_every_lane(lanes_n);
        return false;
      }
      models.exact(dims.params, ex, M, soa.data(), cap, lanes_n);
    }
    const long long m = models.exact ? 0 : rk4_substeps(span, opt.settings.step);
    lanes::Rk4Input rk;
    rk.h = m > 0 ? span / static_cast<double>(m) : 0.0;
    for (long long s = 0; s < m; ++s) {
      rk.t = t0 + static_cast<double>(s) * rk.h;
      rk.k1_is_dx = s == 0;
      const double ts[3] = {rk.t, rk.t + 0.5 * rk.h, rk.t + rk.h};
      try {
        for (int q = 0; q < 3; ++q) {
          for (std::size_t j = 0; j < plant.time_terms.size(); ++j) rk.tt[q][j] = plant.time_terms[j]->at_time(ts[q]);
          if (d_expr) rk.d[q] = d_expr->at_time(ts[q]);
        }
      } catch (...) {
        fail_every_lane(lanes_n);
        return false;
      }
      models.rk4(dims.params, rk, M, soa.data(), cap, lanes_n);
    }
    if ((k + 1) % sgrid.sub == 0 || k + 1 == grid.K)
      for (int j = 0; j < nz; ++j)
        std::copy_n(&at(M.zn + j, 0), lanes_n, &at(M.z + j, 0));
    return true;
  };

  const int nl = L.nloops;
  std::vector<double> es(static_cast<std::size_t>(ne)), us(static_cast<std::size_t>(nu)),
      sig(static_cast<std::size_t>(nl)), Fs(static_cast<std::size_t>(nl));
  // SimOptions::stop_once_settled: a lane that has stayed in the ε-ball long enough
  // (stop_confirmed, on its metric rows) ends at t.
  const double dwell = opt.effective_dwell();
  auto stops_at = [&](int col, double t) {
    return opt.stop_once_settled && at(M.m + 0, col) != 0.0 && stop_confirmed(at(M.m + 1, col), t, dwell);
  };
  for (long long k = 0; !col_job.empty(); ++k) {
    const int active = static_cast<int>(col_job.size());
    bool any_ended = false;  // a lane's disturbance threw this step
    ended.assign(static_cast<std::size_t>(active), 0);
    const double t = grid.t(k);
    const double h = k < grid.K ? grid.step(k) : 0.0;
    in.t = t;
    in.h = h;
    in.h_implicit = k < grid.K ? h : grid.step(grid.K - 1);
    in.have_prev = k > 0;
    in.sample = k % sgrid.sub == 0;
    in.dt_next = grid.t(std::min(k + sgrid.sub, grid.K)) - t;
    try {  // time-only terms, once for the block
      for (std::size_t j = 0; j < plant.time_terms.size(); ++j)
        in.tt[j] = time_term(tt_table[j], *plant.time_terms[j], k, t);
      if (d_expr && !in.d_per_lane) in.d = time_term(d_table, *d_expr, k, t);
    } catch (...) {
      fail_every_lane(active);
      return;
    }
    if (in.d_per_lane) {
      for (int col = 0; col < active; ++col) {
        gather(col, x.data(), z.data(), nullptr);
        try {
          at(M.d, col) = (*d_expr)(t, x.data());
        } catch (...) {
          errors[col_job[static_cast<std::size_t>(col)]] = std::current_exception();
          ended[static_cast<std::size_t>(col)] = 1;
          any_ended = true;
        }
      }
    }

    const bool all_ok = (sampled ? models.sampled : step)(dims.params, laws.params(), in, M, soa.data(), cap, active);
    if (L.track_rate) track_rates(t, active, all_ok);
    if (L.track_bounds)  // sup |x_j| (BoundsTracker) of the lanes whose point is ok, read in place
      for (int col = 0; col < active; ++col)
        if (!ended[static_cast<std::size_t>(col)] && (all_ok || at(M.ok, col) != 0.0))
          jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])].bounds.observe(
              t, &at(M.x, col), static_cast<std::size_t>(cap));
    bool any_stops = false;
    for (int col = 0; col < active && opt.stop_once_settled && !any_stops; ++col) any_stops = stops_at(col, t);
    // The common step: every lane goes on, nothing to record.
    if (all_ok && !any_ended && !any_stops && !recording && k < grid.K && k < opt.settings.max_steps) {
      if (sampled) {
        if (!advance_sampled(k, active)) return;
      } else {
        advance(M, soa.data(), cap, active, h, implicit);
      }
      continue;
    }

    for (int col = 0; col < active; ++col) {
      if (ended[static_cast<std::size_t>(col)]) {  // its disturbance threw: no result
        jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])].running = false;
        continue;
      }
      if (!all_ok && at(M.ok, col) == 0.0) {
        gather(col, x.data(), z.data(), nullptr);
        for (int j = 0; j < nu; ++j) us[j] = at(M.u + j, col);
        SimResult& r = jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])].r;
        stop_failed_run(L, t, x.data(), z.data(), us.data(), opt.divergence_limit, &r);
        finish(col, k, false);
        ended[static_cast<std::size_t>(col)] = 1;
        continue;
      }
      Job& job = jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])];
      const bool last = k == grid.K || stops_at(col, t);
      if (recording && (job.rec.wants(k) || last)) {
        gather(col, x.data(), z.data(), es.data());
        for (int j = 0; j < nu; ++j) us[j] = at(M.u + j, col);
        for (int l = 0; l < nl; ++l) {
          sig[static_cast<std::size_t>(l)] = at(M.sigma + l, col);
          Fs[static_cast<std::size_t>(l)] = L.need_disturbance || implicit ? at(M.F + l, col) : 0.0;
        }
        job.rec.record(t, es.data(), x.data(), us.data(), sig.data(), Fs.data(), z.data());
      }
      if (last) {
        finish(col, k, true);
        ended[static_cast<std::size_t>(col)] = 1;
      } else if (k >= opt.settings.max_steps) {
        job.r.status = SimStatus::work_limit;
        job.r.message = "work limit of " + std::to_string(opt.settings.max_steps) +
                        " steps reached at t = " + std::to_string(t);
        finish(col, k, false);
        ended[static_cast<std::size_t>(col)] = 1;
      }
    }
    compact();
    if (sampled) {
      if (!col_job.empty() && !advance_sampled(k, static_cast<int>(col_job.size()))) return;
    } else if (!col_job.empty()) {
      advance(M, soa.data(), cap, static_cast<int>(col_job.size()), h, implicit);
    }
  }
}

}  // namespace uchosma::sim_detail
