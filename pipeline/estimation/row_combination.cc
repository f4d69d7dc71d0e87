// CombineRows (row_combination.h): columns in blocks of 16, 8 and 4 held in
// registers through all the terms (a row at a time went through memory for
// every term: 5 instructions for 4 products instead of 3), then the last few
// one by one.
#include "estimation/row_combination.h"

#include <cstring>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define AEROID_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define AEROID_VECTOR_CLONES
#endif

namespace aeroid::internal {
namespace {

// Four doubles as one value (GCC's generic vectors: one AVX2 register, or
// two SSE2 ones in the default clone; the same arithmetic per lane).
typedef double Lanes4 __attribute__((vector_size(32)));
inline void LoadLanes(const double* p, Lanes4* v) { std::memcpy(v, p, sizeof *v); }
inline void StoreLanes(const Lanes4* v, double* p) { std::memcpy(p, v, sizeof *v); }

// kB blocks of four columns from column c.
template <int kB>
inline void CombineBlock(const double* base, int n, const double* x, const double* const* row,
                         int c, double* out) {
  Lanes4 a[kB];
  for (int b = 0; b < kB; ++b) {
    if (base)
      LoadLanes(base + c + 4 * b, &a[b]);
    else
      a[b] = Lanes4{0.0, 0.0, 0.0, 0.0};
  }
  for (int q = 0; q < n; ++q) {
    const Lanes4 xq = {x[q], x[q], x[q], x[q]};
    const double* rq = row[q] + c;
    for (int b = 0; b < kB; ++b) {
      Lanes4 v;
      LoadLanes(rq + 4 * b, &v);
      a[b] += xq * v;
    }
  }
  for (int b = 0; b < kB; ++b) StoreLanes(&a[b], out + c + 4 * b);
}

}  // namespace

AEROID_VECTOR_CLONES void CombineRows(const double* base, int n, const double* x,
                                      const double* const* row, int width, double* out) {
  int c = 0;
  for (; c + 16 <= width; c += 16) CombineBlock<4>(base, n, x, row, c, out);
  if (c + 8 <= width) {
    CombineBlock<2>(base, n, x, row, c, out);
    c += 8;
  }
  if (c + 4 <= width) {
    CombineBlock<1>(base, n, x, row, c, out);
    c += 4;
  }
  for (; c < width; ++c) {
    double a = base ? base[c] : 0.0;
    for (int q = 0; q < n; ++q) a += x[q] * row[q][c];
    out[c] = a;
  }
}

}  // namespace aeroid::internal
