#pragma once
// The rows a set of marked rows reaches through a matrix's pattern: for a structurally symmetric
// pattern, the union of their connected components (the PPE's anchored rows and what they
// determine, ppe/floating_components.cpp).
#include <cstdint>
#include <vector>

#include "isph/ppe/csr_matrix.hpp"

namespace isph {

/// Marks in `reached` (0 or 1 a row) every row that a marked row reaches. Sweeps in row order,
/// alternating in direction, follow the marked rows' columns: rows are spatially sorted, so a
/// sweep marks most rows before it arrives at them and reads their columns as a stream. Each
/// reached row's columns are read once; the result is the closure whatever order the rows are in.
void close_reached(const CsrMatrix &A, std::vector<std::uint8_t> &reached, std::vector<int> &stack);

/// Marks every row reached from the rows on `stack` (already marked), emptying it.
void follow_from(const CsrMatrix &A, std::vector<std::uint8_t> &reached, std::vector<int> &stack);

}  // namespace isph
