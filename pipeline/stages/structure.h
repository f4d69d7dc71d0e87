// The structure stage (aeroid-structure): which of the candidate spline
// parameters the data can identify (METHOD.md "Model structure
// determination"). Every knot of every term of the model structure is a
// candidate; the aerodynamic least-squares problem (estimation/aero_problem.h)
// is linearised at the current estimate (the structure's start values or a
// model artifact) with the filter at one tau, each maneuver's Jacobian folded
// at once into its own QR accumulator with the per-maneuver nuisance
// parameters (initial states, biases) projected out, and the best subsets of
// every size are found per coefficient equation by leaps and bounds
// (estimation/subset_selection.h). The size of each equation is chosen by
// the coloured t-ratios of its best subsets (or BIC, BICe, cross-validation
// across maneuvers, PSE, the knee; or set by the analyst), and the structure
// artifact (estimation/structure_artifact.h)
// records it all; the estimate stage takes its selection as free parameters.
//
//   StructureOptions options;
//   options.structure = "workflows/structures/hfb320_linear.toml";
//   options.maneuvers = {"out/m1.h5", "out/m2.h5"};
//   options.output = "out/structure.h5";
//   StructureSummary summary = RunStructure(options, aircraft);
//   std::cout << summary.FullReport();
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "core/maneuver.h"
#include "estimation/aero_problem.h"
#include "estimation/calibration.h"
#include "estimation/subset_selection.h"
#include "estimation/unmodelled_controls.h"
#include "stages/aero_stage_options.h"
#include "io/provenance.h"
#include "model/aircraft.h"
#include "stages/batch.h"

namespace aeroid {

struct StructureOptions : AeroStageOptions {
  std::string structure;               // model structure TOML (workflows/structures/)
  std::vector<std::string> maneuvers;  // maneuver artifacts (.h5)
  std::string calibration;             // calibration artifact of the kinematic stage, "" = none
  std::string model;   // model artifact whose estimates are the linearisation point, "" = start
  std::string output;  // structure artifact to write (.h5), "" = none
  // Filter time constant of the linearisation, s, > 0 (inf = output error).
  // At 0.5 s the synthetic jet's innovations are white with the noise
  // weights (RSS/N near 1); at 0.05 s they are correlated (RSS/N near 2)
  // and every criterion admits spurious terms.
  double tau_s = 0.5;
  // Levenberg-Marquardt iterations with every candidate free (and the
  // nuisance parameters) from that point before linearising, so the problem
  // is linearised at the current estimate of the full candidate model; 0 =
  // linearise at the point itself. [0, 1000]
  int fit_iterations = 10;
  // ... or fewer: the fit ends when an iteration lowers the cost by less than
  // this, relative, (0, 1). It only places the linearisation point, and the
  // subsets' linearised residuals rank the candidates the same to first
  // order wherever along the full model's flat directions (201 candidates
  // on a few maneuvers) it stops: on the bench archive's 20 maneuvers
  // (bench_pipeline 40) the last 4 of 10 iterations at 1e-6 lowered the cost
  // by 2e-4 together, and 1e-4 (6 iterations) chose the same terms, as on
  // the demo (3 iterations instead of 4).
  double fit_tolerance = 1e-4;
  // The fitted channels, noise levels, corrections, instrument biases, K_e,
  // prediction, sensor model and delays: AeroStageOptions
  // (stages/aero_stage_options.h), shared with the estimate stage.
  // Equations searched ("CL", "CD", "CY", "Cl_stab", "Cm", "Cn_stab"); [] =
  // every one with parameters. Parameters of the others stay in the model.
  std::vector<std::string> equations;
  // Also search all candidates as one group ("all"; reported, not selected).
  bool whole_problem = false;
  int max_size = -1;                   // largest subset per equation, -1 = all
  int num_best = 1;                    // best subsets kept per size, 1..1000
  double time_budget_s = 60.0;         // per equation, s, 0 = none
  double dependence_tolerance = 1e-9;  // relative R pivot of a dependent column, (0, 1e-2]
  // Size criterion: colored_t, bic_effective, bic, cv, pse or knee; all are
  // computed and reported. colored_t (every candidate of the chosen subset,
  // and of every smaller size, at least colored_t_min coloured bounds from
  // zero: the Morelli-Klein bound of the residuals' full auto- and
  // cross-correlation plus the calibration's share) is the default. On the
  // twin-jet archives of `aeroid simulate` in calm air, light and strong
  // turbulence, four seeds each (table in workflows/structure/twinjet.toml),
  // it found 90 of the 96 true terms with 20 spurious ones and gave the exact
  // true set in all four light-turbulence runs; BICe found 93 with 54
  // spurious, BIC 95 and 60, CV 95 and 53, PSE 95 and 82, the knee 81 and
  // 24, none exact. The spurious terms BICe kept in light turbulence are many
  // white bounds from zero but about one coloured bound: what the
  // calibration's uncertainty and the residuals' colour leave in the data.
  std::string recommend = "colored_t";
  // colored_t: every candidate of the chosen subset at least this many
  // coloured bounds from zero, > 0.
  double colored_t_min = 3.0;
  bool cv_one_standard_error = true;          // cv: smallest size within one standard error
  bool hold_other_equations_in_model = true;  // others' candidates in while one is searched
  // A candidate whose information (J'J diagonal at the linearisation) is below
  // this share of its term's best-excited knot's is not searched
  // (estimation/subset_selection.h, the excitation rule), [0, 1). 1e-4, not
  // 1 %: a share is relative to a knot the data know very well, and on the
  // demo archive the 25 deg knots of CL, CD and Cm had less than 1 % of the
  // 5 deg knots' information yet the estimate put Cm.alpha[3] at 50 bounds
  // from zero; held at zero, they biased the other knots of the natural
  // spline (calm coverage benchmark, 5 seeds: 58.6 % -> 83.3 % of the
  // estimates within 2 bounds). BIC then decides, as for any candidate.
  double min_excitation = 1e-4;
  // A term the search keeps keeps its knots beyond the flown envelope (a
  // coordinate outside the range holding all but envelope_tail_share of the
  // samples at either end; estimation/exciting_samples.h). Such a knot has no
  // data beyond it, so the search sees little loss in holding it at zero, but
  // zero bends the natural spline inside the envelope too: on 100 clean
  // turbulent maneuvers of the general preset, the dropped 25 deg knots put
  // the 15 deg knots of CD and Cm 4-5 bounds off, and the estimate with them
  // kept had 171 of 181 estimates within 3 bounds against 100 of 126
  // (BENCHMARKS.md, "Knots beyond the flown envelope").
  bool keep_knots_beyond_envelope = true;  // the envelope: envelope_tail_share (shared)
  // The analyst's sizes, overruling the criterion: "CL=4", "Cm=2", ...
  std::vector<std::string> sizes;
  int num_threads = 0;  // worker threads, 0 = all cores

  template <typename V>
  void VisitFields(V& v) {
    v("structure", structure, "model structure TOML file", "");
    v("maneuvers", maneuvers, "maneuver artifacts", "");
    v("calibration", calibration, "calibration artifact, \"\" = none", "");
    v("model", model, "model artifact giving the linearisation point, \"\" = start values", "");
    v("output", output, "structure artifact to write", "");
    v("tau_s", tau_s, "filter time constant of the linearisation, > 0 (inf = output error)", "s");
    v("fit_iterations", fit_iterations,
      "LM iterations of the full candidate model before linearising, 0..1000", "");
    v("fit_tolerance", fit_tolerance,
      "relative cost decrease that ends that fit earlier, (0, 1)", "");
    VisitShared(v);  // stages/aero_stage_options.h
    v("equations", equations, "equations searched, [] = every one with parameters", "");
    v("whole_problem", whole_problem, "also search all candidates as one group", "");
    v("max_size", max_size, "largest subset size per equation, -1 = all", "");
    v("num_best", num_best, "best subsets kept per size, 1..1000", "");
    v("time_budget_s", time_budget_s, "time budget per equation's search, 0 = none", "s");
    v("dependence_tolerance", dependence_tolerance,
      "relative R-factor pivot below which a column counts as dependent, (0, 1e-2]", "");
    v("recommend", recommend, "size criterion: colored_t, bic, bic_effective, cv, pse or knee",
      "");
    v("colored_t_min", colored_t_min,
      "colored_t: smallest |estimate| / coloured bound of every candidate chosen, > 0", "1");
    v("cv_one_standard_error", cv_one_standard_error,
      "cv takes the smallest size within one standard error of the minimum", "");
    v("hold_other_equations_in_model", hold_other_equations_in_model,
      "other equations' candidates stay in the model while one is searched", "");
    v("min_excitation", min_excitation,
      "candidates below this share of their term's best-excited knot's information are not "
      "searched, [0, 1)",
      "1");
    v("keep_knots_beyond_envelope", keep_knots_beyond_envelope,
      "a term the search keeps keeps its knots beyond the flown envelope (held at zero they bend "
      "its spline inside)",
      "");
    v("sizes", sizes, "sizes set by the analyst, e.g. [\"CL=4\"]", "");
    v("num_threads", num_threads, "worker threads, 0 = all cores", "");
  }
  bool IsValid(std::string* error) const;
  SubsetSelectionOptions Selection() const;
};

struct StructureSummary {
  int maneuvers = 0;  // linearised
  long samples = 0;
  int candidates = 0;       // searched columns, all equations
  double cost = 0.0;        // 1/2 sum r^2 at the linearisation point
  double start_cost = 0.0;  // ... at the start point, before the fit
  int fit_iterations = 0;   // LM iterations of the full candidate model
  std::string linearisation_point;
  SubsetSelectionSummary selection;   // per equation; "all" last if searched
  std::vector<std::string> selected;  // the free-parameter set, model order
  // The flown envelope of the spline inputs, and the knots beyond it that
  // `selected` holds because their term is kept though the search left them
  // out (keep_knots_beyond_envelope), model order.
  std::string envelope;
  std::vector<std::string> kept_beyond_envelope;
  // Controls that move in the maneuvers but that no candidate term uses.
  std::vector<UnmodelledControl> unmodelled_controls;
  BatchOutcome outcome;               // per maneuver
  double seconds = 0.0;
  std::string artifact;
  // Maneuvers, cost, per equation the chosen size and why, proven sizes, the
  // selected parameters.
  // For the console: with the run time, failures counted (FailureLines on stderr).
  std::string BriefReport() const { return Report(true); }
  // What the artifact stores: no run time (same inputs, same bytes), failures listed.
  std::string ResultReport() const { return Report(false); }
  std::string Report(bool console) const;
  // The brief report and every equation's size table.
  std::string FullReport() const;
};

// The workflow's second structure (restructure), after the second
// calibration: the first's options, on `calibration`, written to `output`,
// linearised at the first model's estimates (`first_model`) after at most
// kSecondStructureFitIterations LM iterations with every candidate free
// instead of fit_iterations from the start values. Only the calibration
// changed since the first structure, so the fit starts near where the
// first's ended: on the 40-maneuver bench_pipeline archive, 2 or 4 iterations
// from the first model select the same 74 terms as 10 from the start values,
// in half the stage's time (BENCHMARKS.md "The structure stage"). The
// workflow, bench_coverage and bench_pipeline all determine the structure
// again so.
inline constexpr int kSecondStructureFitIterations = 3;
StructureOptions SecondStructureOptions(StructureOptions first, const std::string& first_model,
                                        const std::string& calibration, const std::string& output);

// Reads the maneuvers (a bad one fails alone), applies the calibration,
// linearises, searches, writes the artifact. InputError for bad options, a
// bad structure, calibration or model artifact, or when no maneuver is usable.
StructureSummary RunStructure(const StructureOptions& options, const Aircraft& aircraft);

// The same on maneuvers already in memory (ids must be unique). With
// `calibration` (the one applied to them) and options.calibration_uncertainty
// its covariance counts in the coloured t-ratios.
StructureSummary RunStructureOnManeuvers(const StructureOptions& options, const Aircraft& aircraft,
                                         std::vector<Maneuver> maneuvers,
                                         std::vector<InputRecord> inputs = {},
                                         const Calibration* calibration = nullptr);

// One accumulator per maneuver of the linearised problem over the problem's
// globals: rows [J_g, J_g x - r] of each maneuver at `at`, with the range of
// its local Jacobian projected out (the locals eliminated exactly). A
// maneuver whose filter diverges or whose Jacobian is not finite fails alone
// (in `outcome`, by id); `cost` sums 1/2 r^2 over the others.
struct LinearisedArchive {
  std::vector<QrAccumulator> maneuvers;
  std::vector<std::string> ids;
  double cost = 0.0;
  // Lag-1 autocorrelation of the weighted residuals at the linearisation
  // point, pooled over channels and maneuvers (sum e_i e_{i+1} / sum e_i^2
  // within each channel's time series), clamped to [0, 0.999]: the colour
  // that makes BIC's N an overcount (SizeSelectionOptions).
  double residual_autocorrelation = 0.0;
  // Morelli-Klein middle matrix of the globals (p x p, summed over the
  // maneuvers; see structure_linearise.cc): with M = J'J of a column set A,
  // M_AA^-1 (colored_middle + calibration_middle)_AA M_AA^-1 is the coloured
  // covariance of that subset's estimates. calibration_middle is G G' of the
  // problem's calibration directions (zero without any).
  Eigen::MatrixXd colored_middle, calibration_middle;
  int calibration_directions = 0;
  BatchOutcome outcome;
};
LinearisedArchive LineariseArchive(const AeroProblem& problem, const MultiManeuverEstimate& at,
                                   int num_threads);

}  // namespace aeroid
