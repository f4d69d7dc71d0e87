// Noise levels and weights of the kinematic filter (see kinematic_noise.h).
#include "estimation/kinematic_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/parallel.h"
#include "estimation/brent_minimise.h"
#include "estimation/noise_level.h"

namespace aeroid {
namespace {
double MedianOf(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The noise level addressed by coordinate c: outputs first, then inputs,
// then gusts, then the force pseudo-measurements.
constexpr int kNumLevels = kKinOutputs + kKinInputs + kKinGusts + 4;
double& Level(KinematicNoise& n, int c) {
  if (c < kKinOutputs) return n.output_rms[c];
  if (c < kKinOutputs + kKinInputs) return n.input_rms[c - kKinOutputs];
  if (c < kKinOutputs + kKinInputs + kKinGusts) return n.gust_rms[c - kKinOutputs - kKinInputs];
  const int f = c - kKinOutputs - kKinInputs - kKinGusts;
  return f < 2 ? n.force_rms[f] : n.force_walk[f - 2];
}
}  // namespace

KinematicNoise InitialKinematicNoise(const std::vector<KinematicData>& data,
                                     const std::array<double, kKinStates>& initial_sigma) {
  KinematicNoise noise;
  noise.initial_sigma = initial_sigma;
  for (int j = 0; j < kKinOutputs; ++j) {
    std::vector<double> est;
    for (const KinematicData& d : data) {
      if (!d.has_output[j]) continue;
      const Eigen::VectorXd y = d.outputs.col(j);
      if (!y.allFinite()) continue;
      est.push_back(EstimateNoiseRms(y));
    }
    const double m = MedianOf(est);
    // Quantised or noise-free channels give 0: fall back to a small level.
    noise.output_rms[j] = est.empty() ? 1.0 : std::max(m, j == 0 || j == 6 ? 1e-3 : 1e-5);
  }
  for (int a = 0; a < kKinInputs; ++a) {
    std::vector<double> est;
    for (const KinematicData& d : data) est.push_back(EstimateNoiseRms(d.inputs.col(a)));
    noise.input_rms[a] = std::max(MedianOf(est), a < 3 ? 1e-4 : 1e-6);
  }
  return noise;
}

double KinematicNegLogLikelihood(const KinematicProblem& problem, const KinematicNoise& noise,
                                 int num_threads) {
  const int n = problem.num_maneuvers();
  std::vector<double> nll(n);
  ParallelFor(n, num_threads, [&](int k) {
    KinematicFilterOutput<double> out;
    const auto& lay = problem.layout();
    nll[k] = RunKinematicFilter<double>(problem.data(k), lay.global.data(), lay.local[k].data(),
                                        noise, false, &out)
                 ? out.neg_log_likelihood
                 : std::numeric_limits<double>::infinity();
  });
  return std::accumulate(nll.begin(), nll.end(), 0.0);
}

NoiseSearchResult MaximiseNoiseLikelihood(const KinematicProblem& problem,
                                          const NoiseSearchOptions& options) {
  NoiseSearchResult res;
  res.noise = problem.noise();
  auto nll_at = [&](int c, double log_level) {
    KinematicNoise trial = res.noise;
    Level(trial, c) = std::exp(log_level);
    ++res.evaluations;
    return KinematicNegLogLikelihood(problem, trial, options.num_threads);
  };
  res.initial_nll = KinematicNegLogLikelihood(problem, res.noise, options.num_threads);
  res.evaluations = 1;
  double best = res.initial_nll;
  std::vector<bool> used(kNumLevels, true);
  for (int a = 0; a < kKinGusts; ++a) used[kKinOutputs + kKinInputs + a] = res.noise.gusts();
  for (int a = 0; a < 2; ++a)
    used[kKinOutputs + kKinInputs + kKinGusts + a] =
        res.noise.forces() && res.noise.force_rms[a] > 0.0;
  for (int a = 0; a < 2; ++a)
    used[kKinOutputs + kKinInputs + kKinGusts + 2 + a] =
        res.noise.forces() && res.noise.force_walk[a] > 0.0;
  for (int j = 0; j < kKinOutputs; ++j) {
    bool any = false;
    for (int k = 0; k < problem.num_maneuvers(); ++k) any |= problem.data(k).has_output[j];
    used[j] = any;
  }
  BrentOptions brent;
  brent.tolerance = options.tolerance;
  brent.max_evaluations = options.evaluations_per_level;
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    for (int c = 0; c < kNumLevels; ++c) {
      if (!used[c]) continue;
      // Started at the current level, whose -ln L is `best` (no run).
      const double x0 = std::log(std::max(Level(res.noise, c), 1e-12));
      const BrentResult r =
          BrentMinimise([&](double x) { return nll_at(c, x); }, x0 - std::log(10.0),
                        x0 + std::log(10.0), x0, best, brent);
      if (r.f < best) {  // never accept a worse level than the current one
        best = r.f;
        Level(res.noise, c) = std::exp(r.x);
      }
    }
  }
  res.final_nll = best;
  return res;
}

std::array<double, kKinOutputs> InnovationWeights(const KinematicProblem& problem,
                                                  int num_threads) {
  const int n = problem.num_maneuvers();
  std::vector<std::array<double, 2 * kKinOutputs>> sums(n);
  ParallelFor(n, num_threads, [&](int k) {
    sums[k].fill(0.0);
    KinematicFilterOutput<double> out;
    if (!problem.RunFilter(k, false, &out)) return;
    for (int j = 0; j < kKinOutputs; ++j) {
      for (int i = 0; i < out.variance.rows(); ++i) {
        if (out.variance(i, j) > 0.0) {
          sums[k][j] += out.variance(i, j);
          sums[k][kKinOutputs + j] += 1.0;
        }
      }
    }
  });
  std::array<double, kKinOutputs> w;
  for (int j = 0; j < kKinOutputs; ++j) {
    double s = 0.0, c = 0.0;
    for (int k = 0; k < n; ++k) s += sums[k][j], c += sums[k][kKinOutputs + j];
    w[j] = c > 0.0 ? std::sqrt(s / c) : 1.0;
  }
  return w;
}

}  // namespace aeroid

namespace aeroid {

std::array<double, 2> ForceInnovationWeights(const KinematicProblem& problem, int num_threads) {
  const int n = problem.num_maneuvers();
  std::vector<std::array<double, 4>> sums(n);
  ParallelFor(n, num_threads, [&](int k) {
    sums[k].fill(0.0);
    KinematicFilterOutput<double> out;
    if (!problem.RunFilter(k, false, &out)) return;
    for (int axis = 0; axis < 2; ++axis)
      for (int i = 0; i < out.force_variance.rows(); ++i)
        if (out.force_variance(i, axis) > 0.0) {
          sums[k][axis] += out.force_variance(i, axis);
          sums[k][2 + axis] += 1.0;
        }
  });
  std::array<double, 2> w;
  for (int axis = 0; axis < 2; ++axis) {
    double s = 0.0, c = 0.0;
    for (int k = 0; k < n; ++k) s += sums[k][axis], c += sums[k][2 + axis];
    w[axis] = c > 0.0 ? std::sqrt(s / c) : 1.0;
  }
  return w;
}

}  // namespace aeroid
