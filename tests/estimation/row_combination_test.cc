// internal::CombineRows (estimation/row_combination.h) against the plain
// loop over the terms it replaces in the filter's sensitivity products: the
// same bits for every width (the 16-, 8- and 4-column blocks and the last
// columns), term count, with and without a base row.
#include "estimation/row_combination.h"

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace aeroid::internal {
namespace {

TEST(CombineRows, AddsTheTermsInOrderBitForBitAsThePlainLoop) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  int cases = 0;
  for (int width = 0; width <= 41; ++width)
    for (int terms = 0; terms <= 12; ++terms)
      for (bool with_base : {false, true}) {
        std::vector<std::vector<double>> rows(terms, std::vector<double>(width));
        std::vector<const double*> row_ptr;
        std::vector<double> x(terms), base(width);
        for (auto& r : rows) {
          for (double& v : r) v = n(rng) * std::exp(4.0 * n(rng));  // wide exponent range
          row_ptr.push_back(r.data());
        }
        for (double& v : x) v = n(rng);
        for (double& v : base) v = n(rng);
        std::vector<double> reference(width), out(width, -1.0);
        for (int c = 0; c < width; ++c) {
          reference[c] = with_base ? base[c] : 0.0;
          for (int q = 0; q < terms; ++q) reference[c] += x[q] * rows[q][c];
        }
        CombineRows(with_base ? base.data() : nullptr, terms, x.data(), row_ptr.data(), width,
                    out.data());
        ASSERT_EQ(std::memcmp(out.data(), reference.data(), sizeof(double) * width), 0)
            << "width " << width << ", " << terms << " terms, base " << with_base;
        ++cases;
      }
  EXPECT_EQ(cases, 42 * 13 * 2);
}

}  // namespace
}  // namespace aeroid::internal
