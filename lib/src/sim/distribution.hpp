#pragma once
// The batch layer's side of the distribution over MPI ranks (not installed; docs/cluster.md):
// the wire format of a simulate_batch job's slot and the chunking that cluster::detail::distribute
// (uchosma/sim/cluster.hpp) applies to every distributed loop.
#include <cstddef>
#include <exception>
#include <string>
#include <vector>

#include "uchosma/sim/result.hpp"

namespace uchosma::sim_detail {

/// The size of the next chunk when `left` items remain, on `ranks` ranks, for a rank asking for
/// at least `grain`: guided self-scheduling, half of an even share of what is left,
/// ⌈left / (2 ranks)⌉, but at least `grain` (and at most `left`). The chunks shrink towards the
/// end of a loop, so the last ones to finish are short (docs/cluster.md).
std::size_t guided_chunk(std::size_t left, int ranks, std::size_t grain);

/// The chunks of n items taken in turn with one grain, as bounds 0 = b_0 < b_1 < … < b_K = n
/// (chunk k is [b_k, b_{k+1})): the hand-out of a build without MPI_THREAD_SERIALIZED, which
/// deals them to the ranks in turn, and the sizes the tests check.
std::vector<std::size_t> chunk_bounds(std::size_t n, int ranks, std::size_t grain);

/// The grain of simulate_batch on `ranks` ranks: a whole vector of 8 lanes, unless that leaves
/// a rank without work.
std::size_t batch_grain(std::size_t n, int ranks);

/// One job's slot on the wire: its result, or its error (cluster::detail::append_error).
void append_slot(std::string& out, const SimResult& result, const std::exception_ptr& error);
/// Reads one slot written by append_slot at `p` (advanced past it); throws std::runtime_error
/// when the bytes end early.
void read_slot(const char*& p, const char* end, SimResult* result, std::exception_ptr* error);

}  // namespace uchosma::sim_detail
