// CoefficientModel's default directional Jacobian (coefficient_model.h): the
// whole Jacobian, then the wanted columns.
#include "model/coefficient_model.h"

#include <vector>

#include "core/error.h"

namespace aeroid {

void CoefficientModel::EvaluateWithJacobianOf(const double* inputs, double* outputs,
                                              const int* wanted, int num_wanted,
                                              double* jacobian_row_major) const {
  const int ni = num_inputs(), no = num_outputs();
  AEROID_CHECK(num_wanted >= 0 && (wanted || num_wanted == 0));
  for (int q = 0; q < num_wanted; ++q) AEROID_CHECK(wanted[q] >= 0 && wanted[q] < ni);
  std::vector<double> full(static_cast<size_t>(ni) * no);
  EvaluateWithJacobian(inputs, outputs, full.data());
  for (int o = 0; o < no; ++o)
    for (int q = 0; q < num_wanted; ++q)
      jacobian_row_major[o * num_wanted + q] = full[static_cast<size_t>(o) * ni + wanted[q]];
}

}  // namespace aeroid
