// Morelli & Klein's correction of the Cramer-Rao bounds for coloured
// residuals ("Determining the accuracy of maximum likelihood parameter
// estimates with colored residuals", NASA CR-4637, 1994): the covariance of
// a least-squares estimate whose residuals v are correlated in time is
//   Cov = M^-1 [ sum_i sum_j S_i' R_vv(i - j) S_j ] M^-1,
// M the information matrix, S_i the sensitivity rows (one per output
// channel) of sample i and R_vv(k) the residuals' auto- and cross-correlation
// matrix at lag k, estimated from the residuals themselves. This file
// computes the bracket (the "middle matrix") for one maneuver, every pair of
// output channels included:
//   middle = sum_c sum_d J_c' T_cd J_d,   T_cd(i, j) = R_cd(j - i),
//   R_cd(tau) = 1/sqrt(n_c n_d) sum_i v_c(i) v_d(i + tau),   |tau| < N,
// with v_c zero where channel c has no measurement and n_c its measured
// samples (the biased estimate over all lags: unlike the unbiased one SIDPAC
// uses, it is positive semi-definite, so the corrected variance is never
// negative). The cross-channel terms matter in turbulence: one gust moves
// the residuals of alpha, q and the accelerations together, and with the
// channels taken apart the demo's bounds were too small (75 % coverage of
// 2 bounds over 20 turbulent seeds).
//
// Cost: the Toeplitz form is evaluated in the frequency domain, exactly.
// sum_cd a_c' T_cd b_d = sum_t U_a(t) U_b(t) with U_a(t) = sum_c sum_i
// a_c(i) v_c(t + i) / sqrt(n_c), the residuals' cross-correlation with the
// column; with L >= 2N - 1 (no wrap-around) its spectrum is
//   U_a(w) = sum_c conj(A_c(w)) V_c(w) / sqrt(n_c),   A_c = FFT_L(a_c), V_c = FFT_L(v_c),
// and the form is 1/L sum_w Re(conj(U_a(w)) U_b(w)). Each column of each
// channel costs one real FFT, the middle one symmetric rank update of about
// 2N rows: O(c q N log N + q^2 N) for c channels and q columns, no N x N
// matrix ever formed.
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
