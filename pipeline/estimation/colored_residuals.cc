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

namespace {

// Per frequency bin 0 .. L/2 of the half spectrum: sqrt(mult P(w) / L), mult
// 2 for the bins that stand for a conjugate pair, 1 for 0 and L/2.
Eigen::VectorXd BinWeights(const std::vector<std::complex<double>>& spectrum, int count, int l) {
  const int half = l / 2 + 1;
  Eigen::VectorXd w(half);
  for (int f = 0; f < half; ++f) {
    const double mult = (f == 0 || f == l / 2) ? 1.0 : 2.0;
    w[f] = std::sqrt(mult * std::norm(spectrum[f]) / (static_cast<double>(count) * l));
  }
  return w;
}

}  // namespace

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
  std::vector<std::complex<double>> spec(half);
  Eigen::MatrixXd b(2 * half, q);  // weighted real and imaginary parts, per column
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
    fft.fwd(spec.data(), buf.data(), l);
    const Eigen::VectorXd w = BinWeights(spec, count, l);
    for (int j = 0; j < q; ++j) {
      for (int i = 0; i < n; ++i) {
        const Eigen::Index row = row_of(i, c);
        buf[i] = is_measured(row) ? jacobian(row, j) : 0.0;
      }
      fft.fwd(spec.data(), buf.data(), l);
      for (int f = 0; f < half; ++f) {
        b(f, j) = w[f] * spec[f].real();
        b(half + f, j) = w[f] * spec[f].imag();
      }
    }
    middle.selfadjointView<Eigen::Lower>().rankUpdate(b.transpose());
  }
  middle.triangularView<Eigen::StrictlyUpper>() = middle.transpose();
  return middle;
}

}  // namespace aeroid
