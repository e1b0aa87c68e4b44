#pragma once
// Worst-case convergence reports: `--out DIR` writes DIR/report.json, DIR/report.md and a
// self-contained DIR/report.html (inline SVG made with gnuplot, no network), with the conditions
// checklist, the Lemma 1 verdict, the worst-case table, a settling-time heatmap over the grid
// (2-D slices through the worst case for n > 2), T(R) against the T_max line, the worst
// trajectories and their control, and the chattering figures. Every file is written atomically.
#include <filesystem>
#include <string>
#include <vector>

#include "uchosma/problem/problem.hpp"
#include "uchosma_verify/verifier.hpp"

namespace uchosma::verifier {

struct ReportFiles {
  std::filesystem::path json, markdown, html;
};

/// A section a caller adds after the verifier's own (uchosma-tune: what binds at the tuned gains).
struct ReportSection {
  std::string heading;
  std::string intro;
  std::vector<std::string> items;
};

/// Writes the three report files into `dir` (created if missing). Throws std::runtime_error
/// naming the file when something cannot be written or gnuplot fails.
ReportFiles write_report(const Problem& problem, const VerificationResult& result,
                         const std::filesystem::path& dir, const std::vector<ReportSection>& extra = {});

}  // namespace uchosma::verifier
