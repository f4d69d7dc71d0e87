// The coloured-residual middle matrix by FFT (see colored_residuals.h).
#include "estimation/colored_residuals.h"

#include <algorithm>
#include <complex>

#include <unsupported/Eigen/FFT>

#include "core/error.h"

namespace aeroid {

int ColoredFftLength(int num_samples) {
  for (int l = std::max(4, 2 * num_samples - 1);; ++l) {
    if (l % 4 != 0) continue;
    int m = l;
    for (int f : {2, 3, 5})
      while (m % f == 0) m /= f;
    if (m == 1) return l;
  }
}


Eigen::VectorXd ResidualAutocorrelation(const Eigen::VectorXd& series, int count) {
  const int n = static_cast<int>(series.size());
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
  if (n == 0 || count <= 0) return r;
  const int l = ColoredFftLength(n);
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> buf(l, 0.0);
  std::copy(series.data(), series.data() + n, buf.begin());
  std::vector<std::complex<double>> spec;
  fft.fwd(spec, buf);
  for (auto& z : spec) z = std::norm(z) / count;
  std::vector<double> back;
  fft.inv(back, spec);  // scaled by 1/L
  for (int t = 0; t < n; ++t) r[t] = back[t];
  return r;
}

Eigen::MatrixXd ColoredResidualMiddle(const Eigen::VectorXd& residuals, int channels,
                                      const std::vector<bool>& measured,
                                      const Eigen::MatrixXd& jacobian) {
  const Eigen::Index rows = residuals.size();
  const int q = static_cast<int>(jacobian.cols());
  AEROID_CHECK(channels >= 1 && rows % channels == 0);
  AEROID_CHECK(jacobian.rows() == rows);
  AEROID_CHECK(measured.empty() || static_cast<Eigen::Index>(measured.size()) == rows);
  Eigen::MatrixXd middle = Eigen::MatrixXd::Zero(q, q);
  const int n = static_cast<int>(rows / channels);
  if (n == 0 || q == 0) return middle;
  const int l = ColoredFftLength(n), half = l / 2 + 1;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> buf(l, 0.0);
  std::vector<std::complex<double>> spec(half), v_spec(half);
  // U(w, j) = sum_c conj(J_cj(w)) V_c(w) / sqrt(n_c): the spectrum of the
  // residuals' cross-correlation with column j, summed over channels.
  Eigen::MatrixXcd u = Eigen::MatrixXcd::Zero(half, q);
  auto row_of = [&](int i, int c) { return static_cast<Eigen::Index>(i) * channels + c; };
  auto is_measured = [&](Eigen::Index row) { return measured.empty() || measured[row]; };
  for (int c = 0; c < channels; ++c) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Index row = row_of(i, c);
      const bool m = is_measured(row);
      count += m ? 1 : 0;
      buf[i] = m ? residuals[row] : 0.0;
    }
    if (count == 0) continue;
    std::fill(buf.begin() + n, buf.end(), 0.0);
    fft.fwd(v_spec.data(), buf.data(), l);
    const double scale = 1.0 / std::sqrt(static_cast<double>(count));
    for (int j = 0; j < q; ++j) {
      for (int i = 0; i < n; ++i) {
        const Eigen::Index row = row_of(i, c);
        buf[i] = is_measured(row) ? jacobian(row, j) : 0.0;
      }
      fft.fwd(spec.data(), buf.data(), l);
      // u += conj(J) V scale, written out: the complex product of
      // std::complex went through libgcc's __muldc3 (its NaN and infinity
      // recovery) on every bin. For finite values these are its very
      // operations (x - (-y) is x + y exactly), so the same bits.
      std::complex<double>* uj = u.col(j).data();
      for (int f = 0; f < half; ++f) {
        const double a = spec[f].real(), b = spec[f].imag();
        const double c = v_spec[f].real(), d = v_spec[f].imag();
        const double re = (a * c + b * d) * scale, im = (a * d - b * c) * scale;
        uj[f] = std::complex<double>(uj[f].real() + re, uj[f].imag() + im);
      }
    }
  }
  // middle = 1/L sum over all L bins of Re(conj(U_j) U_k): the half spectrum,
  // interior bins twice (they stand for a conjugate pair).
  Eigen::MatrixXd b(2 * half, q);
  for (int f = 0; f < half; ++f) {
    const double w = std::sqrt(((f == 0 || f == l / 2) ? 1.0 : 2.0) / l);
    b.row(f) = w * u.row(f).real();
    b.row(half + f) = w * u.row(f).imag();
  }
  middle.selfadjointView<Eigen::Lower>().rankUpdate(b.transpose());
  middle.triangularView<Eigen::StrictlyUpper>() = middle.transpose();
  return middle;
}

}  // namespace aeroid
