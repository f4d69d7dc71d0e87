// The unweighted memo of one maneuver's evaluation (see evaluation_memo.h).
#include "estimation/evaluation_memo.h"

#include <vector>

#include "core/error.h"

namespace aeroid {
namespace {

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i])) return false;  // a NaN matches nothing
  return true;
}

}  // namespace

void ApplyChannelWeights(const FilterData& d, ManeuverResiduals* r) {
  const int nout = static_cast<int>(d.fitted.size());
  AEROID_CHECK(nout > 0 && r->residuals.size() % nout == 0);
  std::vector<double> w(nout);
  for (int j = 0; j < nout; ++j) w[j] = 1.0 / d.weight[j];
  // Each row's 1 / W laid out once, then whole columns by it: the same
  // products as w[row % nout] element by element (which, with an integer
  // division per element, was a twentieth of an evaluation of 90 columns).
  const Eigen::Index rows = r->residuals.size();
  Eigen::VectorXd row_w(rows);
  for (Eigen::Index i0 = 0; i0 < rows; i0 += nout)
    for (int j = 0; j < nout; ++j) row_w[i0 + j] = w[j];
  r->residuals.array() *= row_w.array();
  for (Eigen::MatrixXd* jac : {&r->jac_global, &r->jac_local}) {
    if (jac->size() == 0) continue;
    AEROID_CHECK(jac->rows() == rows);
    jac->array().colwise() *= row_w.array();
  }
}

namespace {

bool SameSettings(const FilterSettings& a, const FilterSettings& b) {
  return a.prediction == b.prediction && a.cubic_inputs == b.cubic_inputs && a.tau == b.tau &&
         a.clamped == b.clamped && a.unit_weights == b.unit_weights;
}

}  // namespace

bool EvaluationMemo::Matches(const Eigen::VectorXd& global_values,
                             const Eigen::VectorXd& local_values,
                             const FilterSettings& filter_settings, bool want_jacobians) const {
  return valid && (jacobians || !want_jacobians) && SameSettings(settings, filter_settings) &&
         SameBits(global, global_values) && SameBits(local, local_values);
}

bool EvaluationMemo::StartMatches(const Eigen::VectorXd& global_values,
                                  const Eigen::VectorXd& local_values,
                                  const FilterSettings& filter_settings) const {
  return start.valid && SameSettings(start.settings, filter_settings) &&
         SameBits(start.global, global_values) && SameBits(start.local, local_values);
}

}  // namespace aeroid
