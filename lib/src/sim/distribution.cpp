// The distribution of simulate_batch and distributed_for over MPI ranks (uchosma/sim/cluster.hpp,
// distribution.hpp) and the programs' MPI session; the scheme and its costs are docs/cluster.md.
#include "sim/distribution.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <mutex>
#include <thread>
#include <utility>

#include "uchosma/controllers/registry.hpp"
#include "uchosma/plants/plant.hpp"
#include "uchosma/sim/cluster.hpp"

#ifdef UCHOSMA_WITH_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace uchosma::sim_detail {

// ---- wire format --------------------------------------------------------------------------------
namespace {

// A field added to SimResult or Trajectory must be sent too: these fail to compile until it is
// (append_slot / read_slot below).
static_assert(sizeof(void*) != 8 || sizeof(SimResult) == 480, "SimResult changed: update append_slot/read_slot");
static_assert(sizeof(void*) != 8 || sizeof(Trajectory) == 168, "Trajectory changed: update append_slot/read_slot");

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

void put_string(std::string& out, const std::string& s) {
  put<std::uint64_t>(out, s.size());
  out += s;
}

void put_optional(std::string& out, const std::optional<double>& v) {
  put<std::uint8_t>(out, v ? 1 : 0);
  if (v) put(out, *v);
}

void put_doubles(std::string& out, const std::vector<double>& v) {
  put<std::uint64_t>(out, v.size());
  if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

void put_rows(std::string& out, const std::vector<std::vector<double>>& rows) {
  put<std::uint64_t>(out, rows.size());
  for (const auto& r : rows) put_doubles(out, r);
}

struct Bytes {
  const char*& p;
  const char* end;

  void need(std::size_t n) const {
    if (static_cast<std::size_t>(end - p) < n)
      throw std::runtime_error("distributed batch: the results of a rank end early (corrupt message)");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
  }
  std::string string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(p, p + n);
    p += n;
    return s;
  }
  std::optional<double> optional() {
    if (get<std::uint8_t>() == 0) return std::nullopt;
    return get<double>();
  }
  std::vector<double> doubles() {
    const auto n = get<std::uint64_t>();
    // Compared as a count, not as bytes: n · 8 could wrap for a corrupt n.
    if (n > static_cast<std::uint64_t>(end - p) / sizeof(double))
      throw std::runtime_error("distributed batch: the results of a rank end early (corrupt message)");
    std::vector<double> v(n);
    if (n > 0) std::memcpy(v.data(), p, n * sizeof(double));  // an empty vector's data() may be null
    p += n * sizeof(double);
    return v;
  }
  std::vector<std::vector<double>> rows() {
    const auto n = get<std::uint64_t>();
    std::vector<std::vector<double>> v;
    v.reserve(std::min<std::uint64_t>(n, static_cast<std::uint64_t>(end - p)));
    for (std::uint64_t i = 0; i < n; ++i) v.push_back(doubles());
    return v;
  }
};

// The exception types simulate() throws that callers tell apart (simulator/main.cpp catches
// PlantDomainError and std::invalid_argument); anything else travels as std::runtime_error.
enum class ErrorKind : std::uint8_t { plant_domain = 1, controller_spec, invalid_argument, domain_error, other };

}  // namespace

void append_slot(std::string& out, const SimResult& r, const std::exception_ptr& error) {
  if (error) return cluster::detail::append_error(out, error);
  put<std::uint8_t>(out, 0);
  put<std::uint8_t>(out, static_cast<std::uint8_t>(r.status));
  put<std::uint8_t>(out, static_cast<std::uint8_t>(r.engine));
  put_optional(out, r.settling_time);
  put_optional(out, r.entered_at);
  put(out, r.t_end);
  put(out, r.steps);
  put(out, r.peak_u);
  put(out, r.total_variation);
  put(out, r.integral_u2);
  put(out, r.itae);
  put(out, r.sup_sigma_after_settling);
  put(out, r.disturbance_error_after_settling);
  put<std::uint8_t>(out, r.lumped_rate ? 1 : 0);
  if (r.lumped_rate) {
    put(out, r.lumped_rate->value);
    put(out, r.lumped_rate->t);
    put_doubles(out, r.lumped_rate->x);
  }
  put<std::uint8_t>(out, r.state_bounds ? 1 : 0);
  if (r.state_bounds) {
    put(out, r.state_bounds->late_from);
    put_doubles(out, r.state_bounds->sup_early);
    put_doubles(out, r.state_bounds->sup_late);
    put<std::uint8_t>(out, r.state_bounds->reached_late ? 1 : 0);
    put_doubles(out, r.state_bounds->min);
    put_doubles(out, r.state_bounds->max);
  }
  put_string(out, r.message);
  put<std::uint8_t>(out, r.trajectory ? 1 : 0);
  if (r.trajectory) {
    const Trajectory& t = *r.trajectory;
    put_doubles(out, t.t);
    for (const auto* rows : {&t.e, &t.x, &t.u, &t.sigma, &t.disturbance, &t.disturbance_estimate})
      put_rows(out, *rows);
  }
}

void read_slot(const char*& p, const char* end, SimResult* result, std::exception_ptr* error) {
  Bytes in{p, end};
  const auto tag = in.get<std::uint8_t>();
  *result = SimResult{};
  *error = nullptr;
  if (tag != 0) {
    *error = cluster::detail::read_error(tag, p, end);
    return;
  }
  SimResult& r = *result;
  r.status = static_cast<SimStatus>(in.get<std::uint8_t>());
  r.engine = static_cast<SimEngine>(in.get<std::uint8_t>());
  r.settling_time = in.optional();
  r.entered_at = in.optional();
  r.t_end = in.get<double>();
  r.steps = in.get<long long>();
  r.peak_u = in.get<double>();
  r.total_variation = in.get<double>();
  r.integral_u2 = in.get<double>();
  r.itae = in.get<double>();
  r.sup_sigma_after_settling = in.get<double>();
  r.disturbance_error_after_settling = in.get<double>();
  if (in.get<std::uint8_t>() != 0) {
    LumpedRatePeak peak;
    peak.value = in.get<double>();
    peak.t = in.get<double>();
    peak.x = in.doubles();
    r.lumped_rate = std::move(peak);
  }
  if (in.get<std::uint8_t>() != 0) {
    StateBounds b;
    b.late_from = in.get<double>();
    b.sup_early = in.doubles();
    b.sup_late = in.doubles();
    b.reached_late = in.get<std::uint8_t>() != 0;
    b.min = in.doubles();
    b.max = in.doubles();
    r.state_bounds = std::move(b);
  }
  r.message = in.string();
  if (in.get<std::uint8_t>() != 0) {
    Trajectory t;
    t.t = in.doubles();
    for (auto* rows : {&t.e, &t.x, &t.u, &t.sigma, &t.disturbance, &t.disturbance_estimate}) *rows = in.rows();
    r.trajectory = std::move(t);
  }
}

std::size_t guided_chunk(std::size_t left, int ranks, std::size_t grain) {
  const std::size_t p = static_cast<std::size_t>(std::max(ranks, 1));
  return std::min(left, std::max<std::size_t>({grain, (left + 2 * p - 1) / (2 * p), 1}));
}

std::vector<std::size_t> chunk_bounds(std::size_t n, int ranks, std::size_t grain) {
  std::vector<std::size_t> b{0};
  while (b.back() < n) b.push_back(b.back() + guided_chunk(n - b.back(), ranks, grain));
  return b;
}

std::size_t batch_grain(std::size_t n, int ranks) {
  const std::size_t p = static_cast<std::size_t>(std::max(ranks, 1));
  return std::max<std::size_t>(1, std::min<std::size_t>(8, n / p));  // n / p: every rank a chunk
}

// ---- the world ----------------------------------------------------------------------------------
namespace {

using Clock = std::chrono::steady_clock;

/// What a rank did, printed per rank at the end when UCHOSMA_CLUSTER_STATS is set (the
/// imbalance figures of bench/README.md).
struct Stats {
  double loops = 0, distributed = 0, chunks = 0, items = 0;
  double compute_seconds = 0;  ///< inside Loop::run
  double wait_seconds = 0;     ///< waiting for a chunk from rank 0
  double gather_seconds = 0;   ///< encoding, gathering (with the wait for the slowest rank), decoding
  double bytes = 0;            ///< this rank's share of the gathered outcomes
};

struct World {
  bool mpi = false;         ///< MPI started by the session
  bool finished = false;
  int rank = 0;
  int size = 1;
  bool serialized = false;  ///< MPI_THREAD_SERIALIZED: rank 0 serves chunks from a thread
  int saved_stderr = 2;     ///< this rank's own stderr (ranks > 0 send fd 2 to /dev/null)
  std::atomic<bool> signal{false};
  std::atomic<bool>* agreed_stop = nullptr;
  Stats stats;
#ifdef UCHOSMA_WITH_MPI
  MPI_Comm comm = MPI_COMM_NULL;
#endif
};

World& world() {
  static World w;
  return w;
}

#ifdef UCHOSMA_WITH_MPI
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr int kTagRequest = 7101;
constexpr int kTagChunk = 7102;

/// True when a launcher (mpirun, srun, hydra) started this process, so MPI_Init can find its
/// peers; a process started by hand stays one rank and never starts MPI.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    dprintf(world().saved_stderr, "uchosma: %s failed (MPI error %d)\n", what, rc);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

/// The ranks' agreement at every loop and at the end (cluster.hpp): the maximum over the ranks
/// of {exit code + 1 of a rank that finished, a signal arrived, a rank is still in a loop}.
struct Agreement {
  int leaving = 0, signal = 0, in_loop = 0;
};

Agreement agree(Agreement mine) {
  World& w = world();
  int h[3] = {mine.leaving, mine.signal, mine.in_loop};
  check(MPI_Allreduce(MPI_IN_PLACE, h, 3, MPI_INT, MPI_MAX, w.comm), "MPI_Allreduce");
  return {h[0], h[1], h[2]};
}

[[noreturn]] void leave_with(int code) {
  World& w = world();
  dprintf(w.saved_stderr,
          "uchosma: rank %d: another rank ended with exit code %d while this one was still running; "
          "ending with it (run the command without mpirun to see that rank's message)\n",
          w.rank, code);
  w.finished = true;
  MPI_Finalize();
  std::exit(code);
}

/// Rank 0's hand-out: the next chunk [begin, end) for a rank asking for at least `grain` items.
struct Dealer {
  std::mutex m;
  std::size_t next = 0, n = 0;
  std::pair<std::size_t, std::size_t> take(std::size_t grain, int ranks) {
    std::lock_guard<std::mutex> lock(m);
    const std::size_t begin = next;
    next += guided_chunk(n - next, ranks, grain);
    return {begin, next};
  }
};

/// Rank 0's server thread: one chunk per request, until every other rank has been told that
/// none is left (an empty chunk). Polls with short sleeps, so that it takes no core from the
/// simulations.
void serve_chunks(Dealer& dealer) {
  World& w = world();
  int ended = 0;
  while (ended < w.size - 1) {
    std::uint64_t grain = 1;
    MPI_Request req;
    check(MPI_Irecv(&grain, 1, MPI_UINT64_T, MPI_ANY_SOURCE, kTagRequest, w.comm, &req), "MPI_Irecv");
    MPI_Status st;
    for (int done = 0;;) {
      check(MPI_Test(&req, &done, &st), "MPI_Test");
      if (done) break;
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
    const auto [begin, end] = dealer.take(static_cast<std::size_t>(grain), w.size);
    const std::uint64_t chunk[2] = {begin, end};
    check(MPI_Send(chunk, 2, MPI_UINT64_T, st.MPI_SOURCE, kTagChunk, w.comm), "MPI_Send");
    if (begin == end) ++ended;
  }
}

void distribute_over_ranks(std::size_t n, const cluster::detail::Loop& loop) {
  World& w = world();
  std::vector<std::pair<std::size_t, std::size_t>> mine;
  auto run_chunk = [&](std::size_t begin, std::size_t end) {
    const auto t0 = Clock::now();
    loop.run(begin, end);
    w.stats.compute_seconds += seconds_since(t0);
    w.stats.items += static_cast<double>(end - begin);
    mine.emplace_back(begin, end);
  };
  if (!w.serialized) {  // no server thread: the chunks of chunk_bounds dealt in turn,
    std::uint64_t grain = loop.grain;  // with one grain for all (a rank's thread count may differ)
    check(MPI_Allreduce(MPI_IN_PLACE, &grain, 1, MPI_UINT64_T, MPI_MIN, w.comm), "MPI_Allreduce");
    const std::vector<std::size_t> b = chunk_bounds(n, w.size, static_cast<std::size_t>(grain));
    for (std::size_t k = static_cast<std::size_t>(w.rank); k + 1 < b.size(); k += static_cast<std::size_t>(w.size))
      run_chunk(b[k], b[k + 1]);
  } else if (w.rank == 0) {
    // The main thread makes no MPI call until the server has ended (MPI_THREAD_SERIALIZED).
    Dealer dealer;
    dealer.n = n;
    std::thread server([&] { serve_chunks(dealer); });
    for (;;) {
      const auto [begin, end] = dealer.take(loop.grain, w.size);
      if (begin == end) break;
      run_chunk(begin, end);
    }
    server.join();
  } else {
    // The request for the next chunk goes out before the current one runs, so that its answer
    // is there when the chunk is done: the round trip to rank 0 is hidden behind the runs.
    const std::uint64_t grain = loop.grain;
    std::uint64_t chunk[2] = {0, 0}, next[2] = {0, 0};
    auto t0 = Clock::now();
    check(MPI_Send(&grain, 1, MPI_UINT64_T, 0, kTagRequest, w.comm), "MPI_Send");
    check(MPI_Recv(chunk, 2, MPI_UINT64_T, 0, kTagChunk, w.comm, MPI_STATUS_IGNORE), "MPI_Recv");
    w.stats.wait_seconds += seconds_since(t0);
    while (chunk[0] != chunk[1]) {
      MPI_Request req[2];
      check(MPI_Irecv(next, 2, MPI_UINT64_T, 0, kTagChunk, w.comm, &req[0]), "MPI_Irecv");
      check(MPI_Isend(&grain, 1, MPI_UINT64_T, 0, kTagRequest, w.comm, &req[1]), "MPI_Isend");
      run_chunk(static_cast<std::size_t>(chunk[0]), static_cast<std::size_t>(chunk[1]));
      t0 = Clock::now();
      check(MPI_Waitall(2, req, MPI_STATUSES_IGNORE), "MPI_Waitall");
      w.stats.wait_seconds += seconds_since(t0);
      chunk[0] = next[0];
      chunk[1] = next[1];
    }
  }
  w.stats.chunks += static_cast<double>(mine.size());

  // Every rank's chunks to every rank: begin, end, then the items' outcomes in order.
  const auto t0 = Clock::now();
  std::string buf;
  for (const auto& [begin, end] : mine) {
    put<std::uint64_t>(buf, begin);
    put<std::uint64_t>(buf, end);
    for (std::size_t i = begin; i < end; ++i) loop.encode(i, buf);
  }
  w.stats.bytes += static_cast<double>(buf.size());
  long long len = static_cast<long long>(buf.size());
  std::vector<long long> lens(static_cast<std::size_t>(w.size));
  check(MPI_Allgather(&len, 1, MPI_LONG_LONG, lens.data(), 1, MPI_LONG_LONG, w.comm), "MPI_Allgather");
  long long total = 0;
  for (long long l : lens) total += l;
  // Every rank sees the same sizes, so every rank throws here alike.
  if (total > INT_MAX)
    throw std::runtime_error("distributed loop: the outcomes of " + std::to_string(n) + " items take " +
                             std::to_string(total) + " bytes, more than one MPI message carries (2 GiB); "
                             "record fewer trajectory samples or split the batch");
  std::vector<int> counts(lens.begin(), lens.end()), displs(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r) displs[r] = displs[r - 1] + counts[r - 1];
  std::string all(static_cast<std::size_t>(total), '\0');
  check(MPI_Allgatherv(buf.data(), static_cast<int>(len), MPI_BYTE, all.data(), counts.data(), displs.data(),
                       MPI_BYTE, w.comm),
        "MPI_Allgatherv");
  const char* p = all.data();
  const char* end = all.data() + all.size();
  std::size_t seen = 0;
  while (p < end) {
    Bytes in{p, end};
    const auto b = static_cast<std::size_t>(in.get<std::uint64_t>());
    const auto e = static_cast<std::size_t>(in.get<std::uint64_t>());
    if (!(b < e && e <= n)) throw std::runtime_error("distributed loop: a rank sent an unknown chunk (corrupt message)");
    for (std::size_t i = b; i < e; ++i) loop.decode(i, p, end);
    seen += e - b;
  }
  if (seen != n) throw std::runtime_error("distributed loop: the ranks ran " + std::to_string(seen) + " of " +
                                          std::to_string(n) + " items");
  w.stats.gather_seconds += seconds_since(t0);
}

void print_stats() {
  World& w = world();
  const Stats& s = w.stats;
  const double mine[8] = {s.loops, s.distributed, s.chunks, s.items, s.compute_seconds, s.wait_seconds,
                          s.gather_seconds, s.bytes};
  std::vector<double> all(8 * static_cast<std::size_t>(w.size));
  check(MPI_Gather(mine, 8, MPI_DOUBLE, all.data(), 8, MPI_DOUBLE, 0, w.comm), "MPI_Gather");
  if (w.rank != 0) return;
  std::fprintf(stderr, "uchosma cluster stats: %d ranks, %.0f loops (%.0f distributed)\n", w.size, all[0], all[1]);
  double max_compute = 0, sum_compute = 0;
  for (int r = 0; r < w.size; ++r) {
    const double* a = &all[8 * static_cast<std::size_t>(r)];
    std::fprintf(stderr,
                 "  rank %d: chunks %.0f  items %.0f  compute %.3f s  waiting for chunks %.3f s  gather %.3f s  "
                 "sent %.0f bytes\n",
                 r, a[2], a[3], a[4], a[5], a[6], a[7]);
    max_compute = std::max(max_compute, a[4]);
    sum_compute += a[4];
  }
  if (sum_compute > 0)
    std::fprintf(stderr, "  imbalance (max / mean compute): %.3f\n", max_compute / (sum_compute / w.size));
}
#endif

}  // namespace
}  // namespace uchosma::sim_detail

namespace uchosma::cluster {

using sim_detail::world;

namespace detail {

void append_error(std::string& out, const std::exception_ptr& error) {
  using sim_detail::ErrorKind;
  ErrorKind kind = ErrorKind::other;
  std::string what = "unknown error";
  try {
    std::rethrow_exception(error);
  } catch (const PlantDomainError& e) {
    kind = ErrorKind::plant_domain, what = e.what();
  } catch (const ControllerSpecError& e) {
    kind = ErrorKind::controller_spec, what = e.what();
  } catch (const std::invalid_argument& e) {
    kind = ErrorKind::invalid_argument, what = e.what();
  } catch (const std::domain_error& e) {
    kind = ErrorKind::domain_error, what = e.what();
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
  }
  sim_detail::put<std::uint8_t>(out, static_cast<std::uint8_t>(kind));
  sim_detail::put_string(out, what);
}

std::exception_ptr read_error(std::uint8_t kind, const char*& p, const char* end) {
  using sim_detail::ErrorKind;
  const std::string what = sim_detail::Bytes{p, end}.string();
  switch (static_cast<ErrorKind>(kind)) {
    case ErrorKind::plant_domain: return std::make_exception_ptr(PlantDomainError(what));
    case ErrorKind::controller_spec: return std::make_exception_ptr(ControllerSpecError("", what));
    case ErrorKind::invalid_argument: return std::make_exception_ptr(std::invalid_argument(what));
    case ErrorKind::domain_error: return std::make_exception_ptr(std::domain_error(what));
    default: return std::make_exception_ptr(std::runtime_error(what));
  }
}

int world_size() { return world().size; }

void distribute(std::size_t n, const Loop& loop) {
  auto& w = world();
  if (!w.mpi || w.size == 1) {
    loop.run(0, n);
    return;
  }
#ifdef UCHOSMA_WITH_MPI
  w.stats.loops += 1;
  const sim_detail::Agreement a = sim_detail::agree({0, w.signal.load() ? 1 : 0, 1});
  if (a.leaving > 0) sim_detail::leave_with(a.leaving - 1);
  if (a.signal && w.agreed_stop != nullptr) w.agreed_stop->store(true);
  if (n < 2) {  // one item: every rank runs it, nothing is sent
    loop.run(0, n);
    return;
  }
  w.stats.distributed += 1;
  sim_detail::distribute_over_ranks(n, loop);
#endif
}

}  // namespace detail

// ---- the session ----------------------------------------------------------------------------------

Session::Session(int* argc, char*** argv) {
#ifdef UCHOSMA_WITH_MPI
  auto& w = world();
  if (!sim_detail::launched_by_mpi()) return;
  int provided = MPI_THREAD_SINGLE;
  sim_detail::check(MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
  w.mpi = true;
  w.serialized = provided >= MPI_THREAD_SERIALIZED;
  sim_detail::check(MPI_Comm_dup(MPI_COMM_WORLD, &w.comm), "MPI_Comm_dup");
  MPI_Comm_rank(w.comm, &w.rank);
  MPI_Comm_size(w.comm, &w.size);
  if (w.rank != 0) {  // rank 0 alone prints
    std::fflush(stdout);
    std::fflush(stderr);
    w.saved_stderr = ::dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
      ::close(null);
    }
  }
#else
  (void)argc;
  (void)argv;
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (size == nullptr) size = std::getenv("PMI_SIZE");
  if (size != nullptr && std::atoi(size) > 1)
    std::fprintf(stderr, "uchosma: warning: launched as one of %s ranks, but built without MPI "
                         "(UCHOSMA_MPI=OFF): every rank runs the whole job alone\n", size);
#endif
}

Session::~Session() {
  if (world().mpi && !world().finished) finish(1);
}

int Session::rank() const { return world().rank; }
int Session::size() const { return world().size; }

std::atomic<bool>* Session::signal_flag(std::atomic<bool>* stop) {
  auto& w = world();
  if (!w.mpi || w.size == 1) return stop;
  w.agreed_stop = stop;
  return &w.signal;
}

int Session::finish(int code) {
#ifdef UCHOSMA_WITH_MPI
  auto& w = world();
  if (!w.mpi || w.finished) return code;
  std::fflush(stdout);
  std::fflush(stderr);
  const sim_detail::Agreement a = sim_detail::agree({code + 1, 0, 0});
  // Every rank is here (none still in a loop): the statistics can be gathered.
  if (a.in_loop == 0 && std::getenv("UCHOSMA_CLUSTER_STATS") != nullptr) sim_detail::print_stats();
  w.finished = true;
  MPI_Finalize();
#endif
  return code;
}

}  // namespace uchosma::cluster
