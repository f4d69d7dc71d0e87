// Choosing the subset size from the best subsets of every size, which the
// paper left to the analyst's eye on the residual-versus-parameters curve:
//   PSE_k = RSS_k/N + 2 sigma^2 n_k/N    predicted squared error (Barron; the
//           form of Morelli's SIDPAC) with sigma^2 = RSS_full/(N - n_full);
//   BIC_k = N ln(RSS_k/N) + n_k ln N   (white residuals: every sample an
//           independent observation);
//   BICe_k = (N_e/N) N ln(RSS_k/N) + n_k ln N_e, the same with the effective
//           sample size N_e = N (1 - rho)/(1 + rho) of residuals whose lag-1
//           autocorrelation is rho (an AR(1) colour, as turbulence and model
//           error leave in a filter's innovations): coloured residuals carry
//           fewer independent observations than samples, and BIC with the raw
//           N keeps almost every candidate;
//   CV_k  = (1/N) sum over maneuvers g of the squared prediction error on g of
//           the size-k best subset refitted on all other maneuvers (exact,
//           from per-maneuver QR accumulators);
//   knee  = the size farthest below the chord of the normalised curve
//           (k/K, log RSS_k scaled to [0,1]) drawn from size 0 to size K;
//   colored_t = the largest size k such that the best subsets of every size
//           up to k have every candidate at least colored_t_min coloured
//           bounds from zero (the first size with a weaker one stops it):
//           |b_j| / sigma_j
//           with sigma_j^2 the diagonal of the Morelli-Klein covariance
//           M_A^-1 Mid_AA M_A^-1 of that subset's fit (A = forced + subset,
//           M = J'J, Mid the residuals' full auto- and cross-correlation
//           seen through the Jacobian, plus the calibration's share; see
//           ColoredInformation). A t-ratio (an F-to-enter, as in SIDPAC's
//           stepwise regression) whose variance is the coloured one, not
//           s^2 (J'J)^-1: a candidate enters only if the data, with their
//           colour and the calibration's uncertainty counted, put it
//           significantly away from zero.
// n_k = k + number of forced-in columns. The recommendation is CV with the
// one-standard-error rule (the smallest size whose CV exceeds the minimum's by
// no more than one standard error of that difference, paired across
// maneuvers), or BIC when there are fewer than two maneuvers; every criterion
// and the knee are reported beside it. (Unpaired, the standard error would
// measure how much the maneuvers differ from one another, which is far larger
// than how much the sizes differ, and the rule would pick size 0.)
#pragma once

#include <string>
#include <vector>

#include "estimation/qr_accumulator.h"
#include "estimation/subset_regression.h"

namespace aeroid {

struct SizeSelectionOptions {
  // Criterion recommended: "cv" (falls back to "bic" with < 2 maneuvers),
  // "bic", "pse" or "knee".
  std::string recommend = "cv";
  // CV picks the smallest size within one standard error (of the paired
  // difference across maneuvers) of the minimum (false: the minimum itself).
  bool cv_one_standard_error = true;
  // Worker threads for cross-validation (one maneuver per task); 0 = all.
  int num_threads = 0;
  // colored_t: the smallest coloured t-ratio every candidate of the chosen
  // subset must reach, > 0.
  double colored_t_min = 3.0;
  // Lag-1 autocorrelation rho of the residuals, in [0, 1): not a config key;
  // the structure stage measures it at the linearisation point. 0 = white,
  // and BICe is BIC.
  double residual_autocorrelation = 0.0;

  template <typename V>
  void VisitFields(V& v) {
    v("recommend", recommend,
      "criterion recommended: colored_t (every candidate significant by its coloured bound), "
      "cv, bic, bic_effective (N corrected for the residuals' autocorrelation), pse or knee",
      "");
    v("colored_t_min", colored_t_min,
      "colored_t: smallest |estimate| / coloured bound of every candidate chosen, > 0", "1");
    v("cv_one_standard_error", cv_one_standard_error,
      "cv takes the smallest size within one standard error of the minimum", "");
    v("num_threads", num_threads, "worker threads for cross-validation, 0 = all cores", "");
  }
  bool IsValid(std::string* error) const;
};

struct SizeCriteriaRow {
  int size = 0;            // candidates chosen
  int num_parameters = 0;  // size + forced-in
  double rss = 0.0;
  double pse = 0.0;  // NaN when the full model leaves no degrees of freedom
  double bic = 0.0;
  double bic_effective = 0.0;  // BICe, with the effective sample size
  double cv = 0.0;  // NaN without >= 2 maneuvers
  double cv_standard_error = 0.0;
  // The size's weakest candidate (column index, -1 at size 0 or without
  // coloured information) and its |estimate| / bound, coloured and white
  // (s^2 (J'J)^-1); +inf at size 0, NaN without coloured information.
  int weakest = -1;
  double weakest_t_colored = 0.0, weakest_t_white = 0.0;
  bool proven_optimal = false;
  int64_t subsets_evaluated = 0;
};

struct SizeChoice {
  std::vector<SizeCriteriaRow> rows;  // rows[k] for size k
  int pse_size = -1, bic_size = -1, bic_effective_size = -1, cv_size = -1, knee_size = -1;
  int colored_t_size = -1;  // -1 without coloured information
  double colored_t_min = 0.0;
  double effective_samples = 0.0;  // N_e of BICe
  double residual_autocorrelation = 0.0;
  // Set when the criteria's sizes spread over more than a quarter of the
  // candidates (at least 3): which keep how many, and why they differ (the
  // colour of the residuals, with the weakest term of the larger sizes and
  // its coloured and white t-ratios).
  std::string disagreement;
  int recommended_size = -1;
  std::string criterion;  // the criterion behind recommended_size
  std::string reason;     // one line, with the other criteria beside it
};

// Leave-one-out prediction error of each column set (candidate columns; the
// forced columns are added to every set), per maneuver: result[s][g] is the
// squared error on maneuver g of the fit on every other maneuver.
std::vector<std::vector<double>> CrossValidationErrors(
    const std::vector<QrAccumulator>& maneuvers, const std::vector<int>& forced,
    const std::vector<std::vector<int>>& column_sets, int num_threads);

// Knee of a decreasing curve (values for sizes 0..K), as defined above.
int KneeOfCurve(const std::vector<double>& rss);

// What the coloured t-ratios need: the merged problem the search ran on and
// the Morelli-Klein middle matrix over all its columns (p x p, the residuals'
// correlation seen through the Jacobian, plus any calibration share; the
// structure stage's LinearisedArchive). Either null: no colored_t. The
// column names, if given, name the weakest candidates in the reasons.
struct ColoredInformation {
  const QrAccumulator* total = nullptr;
  const Eigen::MatrixXd* middle = nullptr;
  const std::vector<std::string>* column_names = nullptr;
};

// Per candidate of `subset`: |b_j| / sigma_j of the fit on forced + subset,
// with sigma_j coloured (M^+ Mid M^+ times N / (N - n)) or white (s^2 M^+,
// s^2 = RSS / (N - n)); M^+ the pseudo-inverse on the identifiable
// directions (a candidate in a null direction gets t = 0).
struct SubsetTRatios {
  std::vector<double> colored, white;
};
SubsetTRatios ColoredTRatios(const QrAccumulator& total, const Eigen::MatrixXd& middle,
                             const std::vector<int>& forced, const std::vector<int>& subset);

// `maneuvers` may be empty (no cross-validation); otherwise their merge must
// be the problem the search ran on.
SizeChoice ChooseSubsetSize(const SubsetSearchResult& search,
                            const std::vector<QrAccumulator>& maneuvers,
                            const SizeSelectionOptions& options,
                            const ColoredInformation& colour = {});

}  // namespace aeroid
