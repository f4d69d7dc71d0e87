// Morelli & Klein's correction of the Cramer-Rao bounds for coloured
// residuals ("Determining the accuracy of maximum likelihood parameter
// estimates with colored residuals", NASA CR-4637, 1994): the covariance of
// a least-squares estimate whose residuals v are correlated in time is
//   Cov = M^-1 [ sum_i sum_j S_i' R_vv(i - j) S_j ] M^-1,
// M the information matrix, S_i the sensitivity rows of sample i and R_vv the
// residual autocorrelation, estimated from the residuals themselves. This
// file computes the bracket (the "middle matrix") for one maneuver, one
// output channel at a time (cross-channel correlation is not modelled):
//   middle = sum_c J_c' T_c J_c,   T_c(i, j) = R_c(|i - j|),
//   R_c(tau) = 1/n_c sum_i v_c(i) v_c(i + tau),   tau = 0 .. N - 1,
// with v_c zero where channel c has no measurement and n_c its measured
// samples (the biased estimate over all lags: unlike the unbiased one SIDPAC
// uses, it is positive semi-definite, so the corrected variance is never
// negative).
//
// Cost: the Toeplitz form is evaluated in the frequency domain, exactly. With
// L >= 2N - 1 (no wrap-around) and P = |FFT_L(v_c)|^2 / n_c,
//   a' T_c b = 1/L sum_w P(w) Re(conj(A(w)) B(w)),   A = FFT_L(a), B = FFT_L(b),
// so each column costs one real FFT and the middle one symmetric rank update
// of about 2N rows: O(q N log N + q^2 N) per channel for q columns, no
// N x N matrix ever formed.
//
//   Eigen::MatrixXd mid = ColoredResidualMiddle(r.residuals, r.channels_per_sample,
//                                               r.measured, projected_jacobian);
#pragma once

#include <vector>

#include <Eigen/Core>

namespace aeroid {

// The middle matrix (q x q, symmetric positive semi-definite) of one
// maneuver. `residuals` (rows = N * channels, sample-major: row
// i * channels + c), `measured` (per row, empty = all measured; rows not
// measured must have zero residuals, their Jacobian rows are ignored) and
// `jacobian` (rows x q) as in ManeuverResiduals.
Eigen::MatrixXd ColoredResidualMiddle(const Eigen::VectorXd& residuals, int channels,
                                      const std::vector<bool>& measured,
                                      const Eigen::MatrixXd& jacobian);

// R_c(tau), tau = 0 .. N - 1, of one channel's residual series (zero where not
// measured) with `count` measured samples, as above; by FFT.
Eigen::VectorXd ResidualAutocorrelation(const Eigen::VectorXd& series, int count);

// The FFT length used for N samples: the smallest multiple of 4 >= 2N - 1
// whose other prime factors are 2, 3 and 5 (fast for Eigen's kissfft).
int ColoredFftLength(int num_samples);

}  // namespace aeroid
