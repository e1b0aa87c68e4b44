#pragma once
// Writing output files so that an interruption (even kill -9) never leaves a corrupt one:
// the content goes to a temporary file in the same folder, is flushed, then renamed over the
// target (rename is atomic on POSIX file systems).
#include <filesystem>
#include <string_view>

namespace uchosma {

/// Writes `content` to `path` atomically; creates missing parent folders. Throws
/// std::runtime_error naming the path and the system error when it cannot.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// From now on write_file_atomically writes nothing in this process (and creates no folder):
/// for the ranks other than 0 of an MPI run, which compute the same files rank 0 writes
/// (docs/cluster.md).
void discard_file_output();

}  // namespace uchosma
