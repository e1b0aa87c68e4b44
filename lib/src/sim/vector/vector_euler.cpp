// The vector Euler engine's driver (vector_euler.hpp): lane bookkeeping, time-only terms,
// statuses, messages, recording and compaction around the SIMD step (lane_kernels.hpp). This
// file is compiled for the baseline instruction set; it calls the kernels only after
// cpu_runs_simd_kernels() has said the CPU runs them.
#include "sim/vector/vector_euler.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/vector/lane_kernels.hpp"
#include "uchosma/controllers/uchosma.hpp"
#include "uchosma/plants/car.hpp"
#include "uchosma/plants/robot_arm.hpp"

namespace uchosma::sim_detail {

namespace {

using lanes::Row;

/// Trajectories per block of the vector engine: eight AVX-512 vectors. The time-only terms (r,
/// r', r'', d: muparser, ~28 % of the arm's time at 32 lanes) are evaluated once per step for
/// all of them; the block's rows (kRows × 64 doubles = 16 KB) stay in L1. 128 lanes was 8 %
/// faster on one thread but leaves too few blocks to balance two threads on a loaded machine.
constexpr std::size_t kVectorBlockLanes = 64;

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

const UchosmaController* uchosma_of(const LoopSlot& s) {
  return dynamic_cast<const UchosmaController*>(s.controller);
}

lanes::PowerForm power_form(double p) {
  const SignedPowerForm f(p);
  lanes::PowerForm r;
  r.kind = static_cast<int>(f.kind());
  r.n = f.kind() == SignedPowerForm::Kind::integer ? static_cast<int>(std::lround(p)) : 1;
  r.p = p;
  return r;
}

lanes::LawParams law_params(const LoopSlot& s) {
  const NominalGains& g = uchosma_of(s)->gains().nominal;
  lanes::LawParams lp;
  lp.n = g.n();
  for (int i = 0; i < lp.n; ++i) {
    lp.k[i] = g.k[i];
    lp.eta[i] = g.eta[i];
    lp.p[i] = power_form(g.p[i]);
    lp.q[i] = power_form(g.q[i]);
  }
  lp.lambda1 = s.sta.lambda1;
  lp.lambda2 = s.sta.lambda2;
  lp.mu1 = s.sta.mu1;
  lp.mu2 = s.sta.mu2;
  lp.corrected = s.sta.corrected;
  return lp;
}

// The time-only and per-lane terms of the plant: the arm's reference and d, the car's d.
struct PlantTerms {
  lanes::PlantParams params;
  const std::vector<Expression>* reference = nullptr;  // robot arm, may be empty
  const Expression* d = nullptr;
};

PlantTerms plant_terms(const Plant& plant) {
  PlantTerms t;
  if (const auto* arm = dynamic_cast<const RobotArmPlant*>(&plant)) {
    const RobotArmParams& p = arm->params();
    t.params.kind = lanes::PlantKind::robot_arm;
    t.params.J = p.nominal_J();
    t.params.gl_J = p.gravity * p.l / t.params.J;
    t.params.Jt = p.true_J();
    t.params.gtl_Jt = p.gravity * p.true_l / t.params.Jt;
    t.reference = &arm->reference();
    t.d = &arm->disturbance();
  } else {
    const auto& car = dynamic_cast<const CarPlant&>(plant);
    const CarParams& p = car.params();
    t.params.kind = lanes::PlantKind::car;
    t.params.V = p.speed;
    t.params.L = p.wheelbase;
    t.params.a = p.path_amplitude;
    t.params.w = p.path_frequency;
    t.params.c = p.path_offset;
    t.params.chain_channel = p.disturbance_channel == CarParams::DisturbanceChannel::chain;
    t.d = &car.disturbance();
  }
  return t;
}

// One job of the block: its result, recorder and outcome.
struct Job {
  SimResult r;
  TrajectoryRecorder rec;
  bool running = false;
};

}  // namespace

bool vector_euler_applies(const Layout& L, const SimOptions& opt, bool implicit) {
  if (implicit || opt.settings.method != SimulationMethod::euler || !opt.vector_lanes ||
      !cpu_runs_simd_kernels() || !lanes::step_kernel())
    return false;
  if (L.nloops != 1 || L.n_aug != 0 || L.nu != 1 || !L.measure_all) return false;
  const LoopSlot& s = L.loops[0];
  if (!s.fast || s.integral_z != 0 || s.v_z != 1 || s.z_dim != 2 || !s.has_nominal ||
      !uchosma_of(s))
    return false;
  if (s.order > lanes::kMaxOrder || uchosma_of(s)->gains().nominal.n() != s.order) return false;
  if (dynamic_cast<const RobotArmPlant*>(L.plant)) return L.nx == 2 && s.order == 2;
  if (dynamic_cast<const CarPlant*>(L.plant)) return L.nx == 4 && s.order == 3;
  return false;
}

std::size_t preferred_block_lanes(const Layout& L, const SimOptions& opt) {
  return vector_euler_applies(L, opt, false) ? kVectorBlockLanes : 8;
}

void run_vector_euler_block(const Layout& L, const std::vector<const double*>& ics,
                            const SimOptions& opt, SimResult* const* results,
                            std::exception_ptr* errors) {
  const lanes::StepKernel step = lanes::step_kernel();
  const lanes::AdvanceKernel advance = lanes::advance_kernel();
  const TimeGrid grid(opt.horizon, opt.settings.step);
  const LoopSlot& slot = L.loops[0];
  const lanes::LawParams law = law_params(slot);
  const PlantTerms terms = plant_terms(*L.plant);
  const int nx = L.nx, ne = L.ne, W = lanes::lane_width();
  const std::size_t n = ics.size();
  const int cap = std::max(W, static_cast<int>((n + W - 1) / W) * W);
  std::vector<double> soa(static_cast<std::size_t>(lanes::kRows) * cap, 0.0);
  auto at = [&](int row, int col) -> double& { return soa[static_cast<std::size_t>(row) * cap + col]; };

  std::vector<Job> jobs;
  jobs.reserve(n);
  std::vector<int> col_job;  // running lanes: column → job
  std::vector<double> x(static_cast<std::size_t>(nx)), z(static_cast<std::size_t>(L.nz));
  for (std::size_t i = 0; i < n; ++i) {
    jobs.push_back({SimResult{}, TrajectoryRecorder(L, opt, grid.h), false});
    try {
      initial_state(L, ics[i], x.data(), z.data());
    } catch (...) {
      errors[i] = std::current_exception();
      continue;
    }
    const int col = static_cast<int>(col_job.size());
    for (int j = 0; j < nx; ++j) at(lanes::kX0 + j, col) = x[j];
    at(lanes::kI, col) = z[slot.integral_z];
    at(lanes::kV, col) = z[slot.v_z];
    jobs[i].running = true;
    col_job.push_back(static_cast<int>(i));
  }

  lanes::StepInput in;
  in.eps = opt.eps;
  in.divergence_limit = opt.divergence_limit;
  in.u_limit = opt.settings.u_limit.empty() ? 0.0 : opt.settings.u_limit[0];
  in.need_F = L.need_disturbance;
  in.d_per_lane = terms.d->depends_on_state();
  const bool recording = opt.record_trajectory;

  // Lane values at the current point, for messages and the recorder.
  auto gather = [&](int col, double* xs, double* zs, double* es) {
    for (int j = 0; j < nx; ++j) xs[j] = at(lanes::kX0 + j, col);
    zs[slot.integral_z] = at(lanes::kI, col);
    zs[slot.v_z] = at(lanes::kV, col);
    if (es)
      for (int j = 0; j < ne; ++j) es[j] = at(lanes::kE0 + j, col);
  };
  auto finish = [&](int col, long long k, bool reached_end) {
    Job& job = jobs[static_cast<std::size_t>(col_job[col])];
    job.r.engine = SimEngine::vector_lanes;
    job.r.steps = k;
    job.r.t_end = grid.t(k);
    MetricSums m;
    m.last_inside = at(lanes::kLastInside, col) != 0.0;
    m.candidate_ts = at(lanes::kCandidateTs, col);
    m.sup_sigma = at(lanes::kSupSigma, col);
    m.sup_dist = at(lanes::kSupDist, col);
    m.peak_u = at(lanes::kPeakU, col);
    m.tv = at(lanes::kTv, col);
    m.iu2 = at(lanes::kIu2, col);
    m.itae = at(lanes::kItae, col);
    finish_metrics(m, &job.r, reached_end, opt.effective_dwell());
    job.rec.finish(&job.r);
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
        for (int row = 0; row < lanes::kRows; ++row) at(row, col) = at(row, last);
        col_job[static_cast<std::size_t>(col)] = col_job.back();
      }
      col_job.pop_back();
    }
  };

  std::vector<double> es(static_cast<std::size_t>(ne)), us(1), sig(1), Fs(1);
  for (long long k = 0; !col_job.empty(); ++k) {
    const int active = static_cast<int>(col_job.size());
    bool any_ended = false;  // a lane's disturbance threw this step
    ended.assign(static_cast<std::size_t>(active), 0);
    const double t = grid.t(k);
    const double h = k < grid.K ? grid.step(k) : 0.0;
    in.t = t;
    in.h = h;
    in.have_prev = k > 0;
    try {  // time-only terms, once for the block
      if (terms.reference && !terms.reference->empty()) {
        in.r0 = (*terms.reference)[0].at_time(t);
        in.r1 = (*terms.reference)[1].at_time(t);
        in.r2 = (*terms.reference)[2].at_time(t);
      }
      if (!in.d_per_lane) in.d = terms.d->at_time(t);
    } catch (...) {
      for (int col = 0; col < active; ++col) {
        errors[col_job[static_cast<std::size_t>(col)]] = std::current_exception();
        jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])].running = false;
      }
      return;
    }
    if (in.d_per_lane) {
      for (int col = 0; col < active; ++col) {
        gather(col, x.data(), z.data(), nullptr);
        try {
          at(lanes::kD, col) = (*terms.d)(t, x.data());
        } catch (...) {
          errors[col_job[static_cast<std::size_t>(col)]] = std::current_exception();
          ended[static_cast<std::size_t>(col)] = 1;
          any_ended = true;
        }
      }
    }

    const bool all_ok = step(law, terms.params, in, soa.data(), cap, active);
    // The common step: every lane goes on, nothing to record.
    if (all_ok && !any_ended && !recording && k < grid.K && k < opt.settings.max_steps) {
      advance(soa.data(), cap, active, nx, h);
      continue;
    }

    for (int col = 0; col < active; ++col) {
      if (ended[static_cast<std::size_t>(col)]) {  // its disturbance threw: no result
        jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])].running = false;
        continue;
      }
      if (!all_ok && at(lanes::kOk, col) == 0.0) {
        gather(col, x.data(), z.data(), nullptr);
        us[0] = at(lanes::kU, col);
        std::string why;
        state_ok(L, x.data(), z.data(), us.data(), opt.divergence_limit, &why);
        SimResult& r = jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])].r;
        r.status = SimStatus::diverged;
        r.message = "diverged at t = " + std::to_string(t) + ": " + why;
        finish(col, k, false);
        ended[static_cast<std::size_t>(col)] = 1;
        continue;
      }
      Job& job = jobs[static_cast<std::size_t>(col_job[static_cast<std::size_t>(col)])];
      if (recording && (job.rec.wants(k) || k == grid.K)) {
        gather(col, x.data(), z.data(), es.data());
        us[0] = at(lanes::kU, col);
        sig[0] = at(lanes::kSigma, col);
        Fs[0] = L.need_disturbance ? at(lanes::kF, col) : 0.0;
        job.rec.record(t, es.data(), x.data(), us.data(), sig.data(), Fs.data(), z.data());
      }
      if (k == grid.K) {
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
    if (!col_job.empty()) advance(soa.data(), cap, static_cast<int>(col_job.size()), nx, h);
  }
}

}  // namespace uchosma::sim_detail
