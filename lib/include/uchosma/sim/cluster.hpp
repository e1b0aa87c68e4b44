#pragma once
// Running the programs under mpirun or srun (docs/cluster.md). Every rank runs the same program
// with the same deterministic control flow and takes the same decisions; only the loops of
// simulate_batch (simulate.hpp) and distributed_for (below) are distributed: their items are
// handed out in chunks on demand and the outcomes gathered back to every rank. Rank 0 alone
// prints and writes files. No MPI type appears here: a build without MPI (UCHOSMA_MPI=OFF), or a
// run without mpirun, is one rank.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "uchosma/sim/parallel_for.hpp"

namespace uchosma::cluster {

/// One per process, made first thing in main() and alive until its end. Starts MPI when the
/// process was launched by mpirun or srun (and the build has MPI); otherwise it is the one rank.
/// On ranks other than 0 it sends stdout and stderr to /dev/null.
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const;
  int size() const;
  bool root() const { return rank() == 0; }

  /// The flag the program's SIGINT/SIGTERM handler sets, for a `stop` flag the libraries read
  /// (TuneOptions::stop, VerifyOptions::stop). Alone: `stop` itself. Under MPI: a flag of the
  /// session's; at the start of every distributed loop the ranks agree (a logical or) and set
  /// `stop` on all of them at once, so that every rank sees the stop at the same point.
  std::atomic<bool>* signal_flag(std::atomic<bool>* stop);

  /// Ends the program with exit code `code`: every rank waits for the others (so rank 0 has
  /// written its files before any rank leaves), then MPI ends. A rank that reaches its next
  /// loop after another one has finished ends there, with that rank's code (bad input found by
  /// some ranks only, e.g. a file only their node cannot read). Returns `code`.
  int finish(int code);
};

namespace detail {

/// The type-erased loop behind distributed_for and simulate_batch (lib/src/sim/distribution.cpp).
struct Loop {
  std::function<void(std::size_t begin, std::size_t end)> run;  ///< items [begin, end), this rank's threads
  std::function<void(std::size_t i, std::string& out)> encode;   ///< appends item i's outcome
  std::function<void(std::size_t i, const char*& p, const char* end)> decode;  ///< reads it, on every rank
  std::size_t grain = 1;  ///< smallest chunk this rank asks for
};
/// Alone: loop.run(0, n). Under MPI with more than one rank and n ≥ 2: chunks of the items
/// handed out on demand, then every item encoded on the rank that ran it and decoded on every
/// rank (its own too, so that every rank holds the same bytes); one item is run by every rank.
/// Every rank must call it with the same n.
void distribute(std::size_t n, const Loop& loop);
/// The number of ranks (1 without MPI).
int world_size();
/// An item's error on the wire: a nonzero kind byte, then its message. The kinds keep the
/// exception types callers of simulate() tell apart (PlantDomainError, ControllerSpecError,
/// std::invalid_argument, std::domain_error); any other comes back as std::runtime_error.
void append_error(std::string& out, const std::exception_ptr& error);
std::exception_ptr read_error(std::uint8_t kind, const char*& p, const char* end);

}  // namespace detail

/// parallel_for (parallel_for.hpp) over the ranks of an MPI run and the threads of each:
/// body(i) fills slots[i] for every i, on some rank; afterwards every rank holds every slot.
/// An exception of body(i) is rethrown after every index has run, the lowest index's, as by
/// parallel_for (on a rank that did not run it, as the type append_error keeps, with its
/// message). T is copied as bytes. Alone (no MPI, or one rank): parallel_for.
template <class T, class Body>
void distributed_for(std::vector<T>& slots, int threads, Body&& body) {
  static_assert(std::is_trivially_copyable_v<T>, "distributed_for sends the slots as bytes");
  std::vector<std::exception_ptr> errors(slots.size());
  detail::Loop loop;
  loop.grain = static_cast<std::size_t>(resolve_thread_count(threads));
  loop.run = [&](std::size_t begin, std::size_t end) {
    parallel_for(end - begin, threads, [&](std::size_t k) {
      try {
        body(begin + k);
      } catch (...) {
        errors[begin + k] = std::current_exception();
      }
    });
  };
  loop.encode = [&](std::size_t i, std::string& out) {
    if (errors[i]) return detail::append_error(out, errors[i]);
    out.push_back('\0');
    out.append(reinterpret_cast<const char*>(&slots[i]), sizeof(T));
  };
  loop.decode = [&](std::size_t i, const char*& p, const char* end) {
    if (p == end) throw std::runtime_error("distributed_for: a rank's results end early");
    const auto kind = static_cast<std::uint8_t>(*p++);
    if (kind != 0) {
      errors[i] = detail::read_error(kind, p, end);
      return;
    }
    if (static_cast<std::size_t>(end - p) < sizeof(T)) throw std::runtime_error("distributed_for: a rank's results end early");
    std::memcpy(static_cast<void*>(&slots[i]), p, sizeof(T));
    errors[i] = nullptr;
    p += sizeof(T);
  };
  detail::distribute(slots.size(), loop);
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace uchosma::cluster
