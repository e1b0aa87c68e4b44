#pragma once
// Finding a comparison row by label in the comparison tests (test_paper.cpp,
// test_comparison_uniformity.cpp).
#include <gtest/gtest.h>

#include <string>

#include "uchosma_verify/comparison.hpp"

namespace uchosma::verifier::fixture {

/// The row labelled `label`; a test failure (and the first row) when there is none.
inline const ComparisonRow& row_of(const Comparison& c, const std::string& label) {
  for (const auto& r : c.rows)
    if (r.label == label) return r;
  ADD_FAILURE() << "no row " << label;
  return c.rows.front();
}

}  // namespace uchosma::verifier::fixture
