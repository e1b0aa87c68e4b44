#pragma once
// The programs' main() under mpirun/srun or alone (docs/cluster.md). Header-only.
#include <atomic>

#include "uchosma/report/atomic_file.hpp"
#include "uchosma/sim/cluster.hpp"

namespace uchosma::cli {

/// Runs program(argc, argv) as one rank of an MPI job (or alone): starts the session
/// (uchosma/sim/cluster.hpp), lets rank 0 alone write files, points `signal_flag` (the flag the
/// program's SIGINT/SIGTERM handler sets) at Session::signal_flag(stop), and ends every rank
/// together with the program's exit code.
template <class Program>
int run_program(int argc, char** argv, Program program, std::atomic<bool>** signal_flag = nullptr,
                std::atomic<bool>* stop = nullptr) {
  cluster::Session session(&argc, &argv);
  if (!session.root()) discard_file_output();
  if (signal_flag != nullptr) *signal_flag = session.signal_flag(stop);
  return session.finish(program(argc, argv));
}

}  // namespace uchosma::cli
