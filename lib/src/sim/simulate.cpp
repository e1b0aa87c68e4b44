// simulate(), simulate_batch(), the closed loop of a problem and the options (simulate.hpp).
#include "uchosma/sim/simulate.hpp"
#include "uchosma/sim/cluster.hpp"
#include "uchosma/sim/parallel_for.hpp"
#include "uchosma/sim/summary.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>

#include "sim/distribution.hpp"
#include "sim/engine.hpp"
#include "sim/vector/vector_engine.hpp"
#include "uchosma/controllers/registry.hpp"

namespace uchosma {

std::string_view to_string(SimStatus s) {
  switch (s) {
    case SimStatus::settled: return "settled";
    case SimStatus::not_settled: return "not_settled";
    case SimStatus::diverged: return "diverged";
    case SimStatus::work_limit: return "work_limit";
    case SimStatus::singular_input: return "singular_input";
  }
  return "unknown";
}

std::string_view to_string(SimEngine e) {
  switch (e) {
    case SimEngine::scalar_fixed_step: return "scalar_fixed_step";
    case SimEngine::vector_lanes: return "vector_lanes";
    case SimEngine::sampled: return "sampled";
  }
  return "unknown";
}

bool parse_sim_status(std::string_view text, SimStatus* out) {
  for (SimStatus s : {SimStatus::settled, SimStatus::not_settled, SimStatus::diverged,
                      SimStatus::work_limit, SimStatus::singular_input})
    if (text == to_string(s)) {
      *out = s;
      return true;
    }
  return false;
}

int StateBounds::growing_state() const {
  if (!reached_late) return -1;
  for (std::size_t j = 0; j < sup_late.size() && j < sup_early.size(); ++j)
    if (sup_late[j] > (1.0 + kStateGrowth) * sup_early[j] + kStateFloor) return static_cast<int>(j);
  return -1;
}

std::string entry_note(const SimResult& r) {
  if (!r.entered_at) return "";
  char buf[80];
  std::snprintf(buf, sizeof buf, "entered the ball at %.6g s, too late to confirm", *r.entered_at);
  return buf;
}

std::string describe_settling(const SimResult& r) {
  if (r.status == SimStatus::settled && r.settling_time) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "settled at %.6g s", *r.settling_time);
    return buf;
  }
  if (r.status == SimStatus::not_settled && r.entered_at) return "not settled (" + entry_note(r) + ")";
  return std::string(to_string(r.status));
}

bool SimOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  auto num = [](double v) { return std::to_string(v); };
  if (!(settings.step > 0.0) || !std::isfinite(settings.step))
    return fail("simulation.step = " + num(settings.step) + ": must be finite and > 0");
  if (!(horizon > 0.0) || !std::isfinite(horizon))
    return fail("horizon = " + num(horizon) + ": must be finite and > 0");
  if (settings.step > horizon)
    return fail("simulation.step = " + num(settings.step) + ": must not exceed the horizon " +
                num(horizon));
  if (!(eps > 0.0) || !std::isfinite(eps)) return fail("eps = " + num(eps) + ": must be > 0");
  if (!(divergence_limit > 0.0))
    return fail("divergence_limit = " + num(divergence_limit) + ": must be > 0");
  if (std::isnan(dwell) || dwell >= horizon)
    return fail("dwell = " + num(dwell) + ": must be smaller than the horizon " + num(horizon) +
                " (< 0 for the default)");
  if (!(output_rate >= 0.0) || !std::isfinite(output_rate))
    return fail("output_rate = " + num(output_rate) + ": must be finite and >= 0");
  if (settings.max_steps < 1)
    return fail("simulation.max_steps = " + std::to_string(settings.max_steps) + ": must be >= 1");
  if (settings.method == SimulationMethod::sampled) {
    if (!(settings.sample_period > 0.0) || !std::isfinite(settings.sample_period))
      return fail("simulation.sample_period = " + num(settings.sample_period) +
                  ": must be finite and > 0");
    if (!(ode_rtol > 0.0) || !(ode_atol > 0.0))
      return fail("ode_rtol/ode_atol must be > 0");
  }
  for (std::size_t i = 0; i < settings.encoder_counts.size(); ++i)
    if (!(settings.encoder_counts[i] >= 0.0))
      return fail("simulation.encoder_counts[" + std::to_string(i) + "] = " +
                  num(settings.encoder_counts[i]) + ": must be >= 0 (0 = no quantisation)");
  for (std::size_t i = 0; i < settings.u_limit.size(); ++i)
    if (!(settings.u_limit[i] >= 0.0))
      return fail("simulation.u_limit[" + std::to_string(i) + "] = " + num(settings.u_limit[i]) +
                  ": must be >= 0 (0 = no saturation)");
  return true;
}

double SimOptions::effective_dwell() const {
  if (dwell >= 0.0) return dwell;
  return std::min(std::max(0.05 * horizon, 100.0 * settings.step), 0.5 * horizon);
}

SimOptions sim_options_from_problem(const Problem& problem) {
  SimOptions o;
  o.settings = problem.simulation;
  o.horizon = problem.scenario.horizon;
  o.eps = problem.scenario.eps;
  o.divergence_limit = problem.scenario.divergence_limit;
  o.dwell = problem.scenario.dwell.value_or(-1.0);
  if (!problem.scenario.measured_loops.empty() && problem.plant) {
    const std::vector<LoopInfo> loops = problem.plant->loops();
    for (const std::string& name : problem.scenario.measured_loops)
      for (std::size_t l = 0; l < loops.size(); ++l)
        if (loops[l].name == name) o.measured_loops.push_back(static_cast<int>(l));
  }
  return o;
}

ClosedLoop make_closed_loop(const Problem& problem) {
  if (!problem.plant) throw ControllerSpecError("", "problem '" + problem.name + "' has no plant");
  const std::vector<LoopInfo> loops = problem.plant->loops();
  if (problem.controllers.size() != loops.size())
    throw ControllerSpecError("controller", "problem '" + problem.name + "' has " +
                                                std::to_string(problem.controllers.size()) +
                                                " controller(s) for " +
                                                std::to_string(loops.size()) + " plant loop(s)");
  ClosedLoop cl;
  cl.plant = problem.plant;
  for (std::size_t l = 0; l < loops.size(); ++l)
    cl.controllers.push_back(
        std::shared_ptr<const Controller>(make_controller(problem.controllers[l], loops[l].order)));
  return cl;
}

namespace {

void check_initial_condition(const sim_detail::Layout& L, const std::vector<double>& e0) {
  const std::string coords =
      L.plant->physical_initial_conditions() ? "physical state" : "chain coordinates";
  if (static_cast<int>(e0.size()) != L.ic_dim())
    throw std::invalid_argument("initial condition has " + std::to_string(e0.size()) +
                                " entries; the closed loop needs " + std::to_string(L.ic_dim()) +
                                " (" + coords +
                                (L.n_aug ? ", then z2 of each first-order super-twisting loop)"
                                         : ")"));
  for (std::size_t i = 0; i < e0.size(); ++i)
    if (!std::isfinite(e0[i]))
      throw std::invalid_argument("initial condition entry " + std::to_string(i + 1) +
                                  " is not finite");
}

SimResult run(const sim_detail::Layout& L, const std::vector<double>& e0, const SimOptions& opt) {
  check_initial_condition(L, e0);
  switch (opt.settings.method) {
    case SimulationMethod::euler: return sim_detail::run_fixed_step(L, e0, opt, false);
    case SimulationMethod::implicit: return sim_detail::run_fixed_step(L, e0, opt, true);
    case SimulationMethod::sampled: return sim_detail::run_sampled(L, e0, opt);
  }
  throw std::invalid_argument("unknown simulation method");
}

}  // namespace

SimResult simulate(const ClosedLoop& loop, const std::vector<double>& e0, const SimOptions& opt) {
  std::string why;
  if (!opt.IsValid(&why)) throw std::invalid_argument("invalid SimOptions: " + why);
  return run(sim_detail::make_layout(loop, opt), e0, opt);
}

bool runs_on_vector_engine(const ClosedLoop& loop, const SimOptions& opt) {
  return sim_detail::vector_engine_applies(sim_detail::make_layout(loop, opt));
}

BatchSummary simulate_batch(const ClosedLoop& loop, const std::vector<BatchJob>& jobs,
                            const SimOptions& opt, int threads) {
  std::string why;
  if (!opt.IsValid(&why)) throw std::invalid_argument("invalid SimOptions: " + why);
  BatchSummary out;
  const std::size_t n = jobs.size();
  out.results.resize(n);
  // Static slots: job i writes results[i] only, so the outcome does not depend on which thread
  // ran it or in which order; the aggregate is computed afterwards in job order.
  //
  // Fixed-step jobs run in blocks of consecutive jobs that share a closed loop, in lockstep
  // (run_fixed_step_block: time-only terms once per step for the block). Every lane performs
  // the operations of a lone simulate(), so results do not depend on the blocking either. The
  // block size leaves at least two blocks per thread, so small batches still use every thread;
  // at most 8 trajectories per block on the scalar engine (a block's state stays in L1), 64 on
  // the vector engine, in whole vectors (preferred_block_shape).
  bool fixed_step = opt.settings.method != SimulationMethod::sampled;
  const std::size_t nt = static_cast<std::size_t>(resolve_thread_count(threads));
  // The layout of `loop` is made once for every block that runs it (jobs with a loop of their
  // own make theirs); a malformed closed loop is reported by each of its blocks.
  sim_detail::Layout shared_layout;
  std::exception_ptr shared_layout_error;
  try {
    shared_layout = sim_detail::make_layout(loop, opt);
  } catch (...) {
    shared_layout_error = std::current_exception();
  }
  sim_detail::BlockShape shape;
  // `sampled` is blocked too where the vector engine runs it (its blocks fall back to run_sampled
  // lane by lane for a job loop of their own that it does not run: run_fixed_step_block).
  if (!fixed_step && !shared_layout_error) fixed_step = sim_detail::vector_engine_applies(shared_layout);
  if (fixed_step && !shared_layout_error) shape = sim_detail::preferred_block_shape(shared_layout);
  auto loop_of = [&](std::size_t i) -> const ClosedLoop& { return jobs[i].loop ? *jobs[i].loop : loop; };
  std::vector<std::exception_ptr> errors(n);
  // Jobs [first, last) on this process's threads: the whole batch, or under MPI the chunks this
  // rank is handed (sim/distribution.hpp); the blocks are cut inside the range.
  auto run_range = [&](std::size_t first, std::size_t last) {
    const std::size_t m = last - first;
    std::size_t lanes = fixed_step ? std::clamp<std::size_t>(m / (2 * nt), 1, shape.max_lanes) : 1;
    if (fixed_step && shape.multiple > 1)  // whole vectors: fewer blocks, the same results
      lanes = std::min(shape.max_lanes, (lanes + shape.multiple - 1) / shape.multiple * shape.multiple);
    struct Block {
      std::size_t begin, end;
    };
    std::vector<Block> blocks;
    for (std::size_t i = first; i < last;) {
      std::size_t j = i + 1;
      while (j < last && j - i < lanes && &loop_of(j) == &loop_of(i)) ++j;
      blocks.push_back({i, j});
      i = j;
    }
    parallel_for(blocks.size(), threads, [&](std::size_t b) {
      const Block blk = blocks[b];
      if (blk.end - blk.begin == 1) {
        try {
          out.results[blk.begin] = simulate(loop_of(blk.begin), jobs[blk.begin].e0, opt);
        } catch (...) {
          errors[blk.begin] = std::current_exception();
        }
        return;
      }
      std::vector<const double*> ics;
      std::vector<SimResult*> slots;
      std::vector<std::size_t> index;
      sim_detail::Layout own;
      const bool shared = &loop_of(blk.begin) == &loop;
      try {
        if (shared && shared_layout_error) std::rethrow_exception(shared_layout_error);
        if (!shared) own = sim_detail::make_layout(loop_of(blk.begin), opt);
      } catch (...) {
        for (std::size_t i = blk.begin; i < blk.end; ++i) errors[i] = std::current_exception();
        return;
      }
      const sim_detail::Layout& L = shared ? shared_layout : own;
      for (std::size_t i = blk.begin; i < blk.end; ++i) {
        try {
          check_initial_condition(L, jobs[i].e0);
        } catch (...) {
          errors[i] = std::current_exception();
          continue;
        }
        ics.push_back(jobs[i].e0.data());
        slots.push_back(&out.results[i]);
        index.push_back(i);
      }
      std::vector<std::exception_ptr> lane_errors(ics.size());
      sim_detail::run_fixed_step_block(L, ics, opt, opt.settings.method == SimulationMethod::implicit,
                                       slots.data(), lane_errors.data());
      for (std::size_t a = 0; a < index.size(); ++a)
        if (lane_errors[a]) errors[index[a]] = lane_errors[a];
    });
  };
  // Alone: run_range(0, n). Under MPI: chunks of the jobs on every rank, every result to every
  // rank (uchosma/sim/cluster.hpp, docs/cluster.md).
  cluster::detail::Loop spread;
  spread.run = run_range;
  spread.encode = [&](std::size_t i, std::string& bytes) { sim_detail::append_slot(bytes, out.results[i], errors[i]); };
  spread.decode = [&](std::size_t i, const char*& p, const char* end) {
    sim_detail::read_slot(p, end, &out.results[i], &errors[i]);
  };
  spread.grain = sim_detail::batch_grain(n, cluster::detail::world_size());
  cluster::detail::distribute(n, spread);
  // As parallel_for: the error of the lowest job index, after every job has run.
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);

  const ScenarioOutcome o = summarize_runs(out.results, opt.horizon);
  out.worst_job = o.worst;
  out.worst_settling_time = o.worst_settling_time;
  out.settled_fraction = o.settled_fraction;
  out.peak_u = o.peak_u;
  out.peak_u_job = o.peak_u_index;
  return out;
}

}  // namespace uchosma
