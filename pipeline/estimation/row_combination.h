// One row of a small matrix product, for the sensitivity products of the
// simple filter and the RK4 transition: out = base + x_0 row_0 + ... +
// x_{n-1} row_{n-1} over `width` columns, the terms added in that order for
// every column, so the bits are those of the plain loop over the terms. It
// runs on 4 doubles at a time where the processor has AVX2 (no FMA: the
// bits are the same in both clones).
#pragma once

namespace aeroid::internal {

// out[c] = (base ? base[c] : 0) + x[0] row[0][c] + ... (left to right) for
// c < width. `out` may not overlap any row or base.
void CombineRows(const double* base, int n, const double* x, const double* const* row, int width,
                 double* out);

}  // namespace aeroid::internal
