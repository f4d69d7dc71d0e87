// Residuals and exact (Jet) Jacobians of the kinematic problem (see
// kinematic_problem.h).
#include "estimation/kinematic_problem.h"

#include <cmath>
#include <limits>

#include <algorithm>

#include "core/error.h"

namespace aeroid {

KinematicProblem::KinematicProblem(const std::vector<KinematicData>* data, KinematicLayout layout,
                                   KinematicNoise noise, std::array<double, kKinOutputs> weights)
    : data_(data), layout_(std::move(layout)), noise_(noise), weights_(weights) {
  AEROID_CHECK(data_ != nullptr);
  AEROID_CHECK(layout_.global.size() == kin::kNumGlobal);
  AEROID_CHECK(layout_.local.size() == data_->size());
  AEROID_CHECK(std::is_sorted(layout_.free_global.begin(), layout_.free_global.end()));
  AEROID_CHECK(std::is_sorted(layout_.free_local.begin(), layout_.free_local.end()));
  for (const auto& l : layout_.local) AEROID_CHECK(l.size() == kin::kNumLocal);
  for (const KinematicData& d : *data_) {
    std::vector<int> c;
    for (int j = 0; j < kKinOutputs; ++j)
      if (d.has_output[j]) c.push_back(j);
    for (int axis = 0; axis < 2; ++axis)
      if (noise_.forces() && noise_.force_rms[axis] > 0.0 && d.has_force[axis])
        c.push_back(kForceZ + axis);
    channels_.push_back(std::move(c));
  }
}

MultiManeuverEstimate KinematicProblem::InitialEstimate() const {
  MultiManeuverEstimate est;
  est.global.resize(num_global());
  for (int m = 0; m < num_global(); ++m) est.global[m] = layout_.global[layout_.free_global[m]];
  if (std::isfinite(layout_.max_delay_s)) {
    est.global_lower.setConstant(num_global(), -std::numeric_limits<double>::infinity());
    est.global_upper.setConstant(num_global(), std::numeric_limits<double>::infinity());
    for (int m = 0; m < num_global(); ++m) {
      const int j = layout_.free_global[m];
      if (j < kin::kDelayOut || j >= kin::kDelayOut + kKinOutputs) continue;
      est.global_lower[m] = -layout_.max_delay_s;
      est.global_upper[m] = layout_.max_delay_s;
    }
  }
  for (int k = 0; k < num_maneuvers(); ++k) {
    Eigen::VectorXd l(num_local(k));
    for (int m = 0; m < num_local(k); ++m) l[m] = layout_.local[k][layout_.free_local[m]];
    est.local.push_back(l);
  }
  return est;
}

Eigen::VectorXd KinematicProblem::FullGlobal(const Eigen::VectorXd& free_global) const {
  AEROID_CHECK(free_global.size() == num_global());
  Eigen::VectorXd g = layout_.global;
  for (int m = 0; m < num_global(); ++m) g[layout_.free_global[m]] = free_global[m];
  return g;
}

Eigen::VectorXd KinematicProblem::FullLocal(const Eigen::VectorXd& free_local, int k) const {
  AEROID_CHECK(free_local.size() == num_local(k));
  Eigen::VectorXd l = layout_.local[k];
  for (int m = 0; m < num_local(k); ++m) l[layout_.free_local[m]] = free_local[m];
  return l;
}

void KinematicProblem::Adopt(const MultiManeuverEstimate& est) {
  layout_.global = FullGlobal(est.global);
  for (int k = 0; k < num_maneuvers(); ++k) layout_.local[k] = FullLocal(est.local[k], k);
}

bool KinematicProblem::RunFilter(int k, bool want_states,
                                 KinematicFilterOutput<double>* out) const {
  return RunKinematicFilter<double>(data(k), layout_.global.data(), layout_.local[k].data(), noise_,
                                    want_states, out);
}

namespace {
// Innovation, variance and weight of channel ch (an output, or a force
// pseudo-measurement at kKinOutputs + axis) at sample i.
template <typename T>
const T& InnovationOf(const KinematicFilterOutput<T>& f, int i, int ch) {
  return ch < kKinOutputs ? f.innovation(i, ch) : f.force_innovation(i, ch - kKinOutputs);
}
template <typename T>
double VarianceOf(const KinematicFilterOutput<T>& f, int i, int ch) {
  return ch < kKinOutputs ? f.variance(i, ch) : f.force_variance(i, ch - kKinOutputs);
}
}  // namespace

template <typename T>
void KinematicProblem::FillResiduals(int k, const KinematicFilterOutput<T>& f,
                                     ManeuverResiduals* out) const {
  const std::vector<int>& ch = channels_[k];
  const int nc = static_cast<int>(ch.size());
  Eigen::VectorXd* r = &out->residuals;
  r->resize(static_cast<Eigen::Index>(data(k).n) * nc);
  // Layout for the statistics; a sample without a measurement has variance 0.
  out->channels_per_sample = std::max(nc, 1);
  out->measured.assign(r->size(), true);
  for (int i = 0; i < data(k).n; ++i)
    for (int c = 0; c < nc; ++c) {
      (*r)[i * nc + c] = ValueOf(InnovationOf(f, i, ch[c])) / Weight(ch[c]);
      out->measured[i * nc + c] = VarianceOf(f, i, ch[c]) > 0.0;
    }
}

bool KinematicProblem::Evaluate(int k, const Eigen::VectorXd& global, const Eigen::VectorXd& local,
                                bool want_jacobians, ManeuverResiduals* out) const {
  const Eigen::VectorXd g = FullGlobal(global);
  const Eigen::VectorXd l = FullLocal(local, k);
  if (!want_jacobians) {
    KinematicFilterOutput<double> f;
    if (!RunKinematicFilter<double>(data(k), g.data(), l.data(), noise_, false, &f)) return false;
    FillResiduals(k, f, out);
    return true;
  }
  using Jet = ceres::Jet<double, kKinJetWidth>;
  const int ng = num_global(), nl = num_local(k), np = ng + nl;
  const std::vector<int>& ch = channels_[k];
  const int nc = static_cast<int>(ch.size());
  const Eigen::Index m = static_cast<Eigen::Index>(data(k).n) * nc;
  out->jac_global.setZero(m, ng);
  out->jac_local.setZero(m, nl);
  std::vector<Jet> gj(kin::kNumGlobal), lj(kin::kNumLocal);
  KinematicFilterOutput<Jet> f;
  // At least one pass, so the residuals come out even with no free parameter.
  for (int c0 = 0; c0 < std::max(np, 1); c0 += kKinJetWidth) {
    for (int i = 0; i < kin::kNumGlobal; ++i) gj[i] = Jet(g[i]);
    for (int i = 0; i < kin::kNumLocal; ++i) lj[i] = Jet(l[i]);
    for (int col = c0; col < std::min(np, c0 + kKinJetWidth); ++col) {
      if (col < ng)
        gj[layout_.free_global[col]].v[col - c0] = 1.0;
      else
        lj[layout_.free_local[col - ng]].v[col - c0] = 1.0;
    }
    if (!RunKinematicFilter<Jet>(data(k), gj.data(), lj.data(), noise_, false, &f)) return false;
    if (c0 == 0) FillResiduals(k, f, out);
    for (int i = 0; i < data(k).n; ++i) {
      for (int c = 0; c < nc; ++c) {
        const Jet& v = InnovationOf(f, i, ch[c]);
        const double w = Weight(ch[c]);
        for (int col = c0; col < std::min(np, c0 + kKinJetWidth); ++col) {
          const double dv = v.v[col - c0] / w;
          if (col < ng)
            out->jac_global(i * nc + c, col) = dv;
          else
            out->jac_local(i * nc + c, col - ng) = dv;
        }
      }
    }
  }
  return true;
}

}  // namespace aeroid
