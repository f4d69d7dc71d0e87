// The structure stage on a small synthetic archive: it recovers which terms
// of a synthetic increment are present and which absent, writes a structure
// artifact that follows schemas/structure.schema.toml and reads back, the
// estimate stage takes its selection as free parameters, and bad options
// give clear errors.
#include "stages/structure.h"

#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/progress.h"
#include "estimation/aero_test_case.h"
#include "estimation/model_artifact.h"
#include "estimation/structure_artifact.h"
#include "io/schema_check.h"
#include "stages/estimate.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

// Candidates: a CL(alpha) spline and one term more per equation than the
// truth has (TruthModel below: the present terms of kTrueValues).
const char* kCandidateToml = R"(
format = "aeroid-model-structure-1"
name = "candidate increment"
[reference]
wing_area = 50.0
span = 20.0
chord = 2.7
reference_speed = 110.0
[knots]
alpha = {values = [0, 3, 6], unit = "deg"}
[[term]]
coefficient = "CL"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
[[term]]
coefficient = "CL"
name = "CLq"
multiplier = "q_hat"
[[term]]
coefficient = "CD"
name = "CD0"
[[term]]
coefficient = "CD"
name = "CDde"
multiplier = "delta_e"
[[term]]
coefficient = "CY"
name = "CYb"
multiplier = "beta"
[[term]]
coefficient = "Cm"
name = "Cm0"
[[term]]
coefficient = "Cm"
name = "Cmalpha"
multiplier = "alpha"
[[term]]
coefficient = "Cm"
name = "Cmq"
multiplier = "q_hat"
[[term]]
coefficient = "Cm"
name = "Cmde"
multiplier = "delta_e"
[[term]]
coefficient = "Cl_stab"
name = "Clp"
multiplier = "p_hat"
[[term]]
coefficient = "Cl_stab"
name = "Clb"
multiplier = "beta"
[[term]]
coefficient = "Cn_stab"
name = "Cnb"
multiplier = "beta"
[[term]]
coefficient = "Cn_stab"
name = "Cnr"
multiplier = "r_hat"
)";

// The present terms and their true values; every other candidate is absent.
const std::vector<std::pair<std::string, double>> kTrueValues = {
    {"CL.alpha[0]", 0.05}, {"CL.alpha[1]", 0.02},  {"CL.alpha[2]", 0.06},
    {"CD.CD0", 0.006},     {"Cm.Cm0", 0.01},       {"Cm.Cmalpha", -0.20},
    {"Cm.Cmq", -4.0},      {"Cl_stab.Clp", -0.10}, {"Cn_stab.Cnb", 0.03}};

IncrementModel TruthModel() {
  IncrementModel m = LoadModelStructureString(kCandidateToml, "candidates");
  std::vector<double> v(m.parameter_count(), 0.0);
  for (const auto& [name, value] : kTrueValues) v[*m.FindParameter(name)] = value;
  m.SetParameterValues(v);
  return m;
}

struct Case {
  std::string dir, structure;
  std::vector<Maneuver> archive;
};

Case MakeCase() {
  SetProgressSink({});
  Case c;
  c.dir = testing::ScratchDir();
  c.structure = c.dir + "/candidates.toml";
  std::ofstream(c.structure) << kCandidateToml;
  c.archive = testing_aero::SyntheticArchive(TruthModel(), 4, 20.0);
  return c;
}

StructureOptions Options(const Case& c) {
  StructureOptions o;
  o.structure = c.structure;
  o.initial_states = {"u", "w", "q", "theta"};
  o.output_biases = {"alpha"};
  o.num_threads = 2;
  return o;
}

const std::vector<std::string> kTrueTerms = {"CL.alpha[0]", "CL.alpha[1]", "CL.alpha[2]",
                                             "CD.CD0",      "Cm.Cm0",      "Cm.Cmalpha",
                                             "Cm.Cmq",      "Cl_stab.Clp", "Cn_stab.Cnb"};

// The artifact, its read-back and the estimate stage's use of it, whatever
// the selection.
// The estimate stage's options on the selection `options` wrote: one tau
// case, a few iterations, the structure run's initial states and biases.
EstimateOptions EstimateOnSelection(const Case& c, const StructureOptions& options,
                                    int max_iterations) {
  EstimateOptions estimate;
  estimate.structure = c.structure;
  estimate.structure_selection = options.output;
  estimate.taus_s = {0.05};
  estimate.max_iterations = max_iterations;
  estimate.initial_states = options.initial_states;
  estimate.output_biases = options.output_biases;
  estimate.num_threads = 2;
  estimate.output = c.dir + "/model.h5";
  return estimate;
}

TEST(Structure, WritesASelectionThatFollowsItsSchemaReadsBackAndFeedsTheEstimate) {
  Case c = MakeCase();
  StructureOptions options = Options(c);
  options.output = c.dir + "/structure.h5";
  const StructureSummary s =
      RunStructureOnManeuvers(options, testing_aero::Baseline(), std::move(c.archive));
  EXPECT_EQ(s.maneuvers, 4);
  EXPECT_EQ(s.candidates, 15);
  ASSERT_EQ(s.selection.equations.size(), 6u);
  EXPECT_TRUE(CheckArtifactAgainstSchema(options.output,
                                         testing::SourcePath("schemas/structure.schema.toml"))
                  .empty());
  const StructureArtifact a = ReadStructureArtifact(options.output);
  EXPECT_EQ(a.selected, s.selected);
  EXPECT_EQ(a.maneuvers, 4);
  const EstimateOptions estimate = EstimateOnSelection(c, options, 2);
  const EstimateSummary e = RunEstimateOnManeuvers(
      estimate, testing_aero::Baseline(), testing_aero::SyntheticArchive(TruthModel(), 2, 10.0));
  ASSERT_EQ(e.parameters.size(), s.selected.size() + 1);  // and K_e
  for (size_t j = 0; j < s.selected.size(); ++j) EXPECT_EQ(e.parameters[j].name, s.selected[j]);
  EXPECT_EQ(e.parameters.back().name, "K_e");
}

// The workflow's second structure (SecondStructureOptions): linearised at the
// first model's estimates after at most kSecondStructureFitIterations LM
// iterations with every candidate free, the model named in the summary and
// hashed in the artifact's provenance; on this archive it selects what the
// first did.
TEST(Structure, TheSecondStructureStartsFromTheFirstModelWithFewerIterations) {
  Case c = MakeCase();
  StructureOptions first = Options(c);
  first.output = c.dir + "/structure_first.h5";
  ASSERT_GT(first.fit_iterations, kSecondStructureFitIterations);
  const StructureSummary s1 = RunStructureOnManeuvers(first, testing_aero::Baseline(), c.archive);
  const EstimateOptions estimate = EstimateOnSelection(c, first, 3);
  RunEstimateOnManeuvers(estimate, testing_aero::Baseline(), c.archive);

  const StructureOptions second =
      SecondStructureOptions(first, estimate.output, "", c.dir + "/structure.h5");
  EXPECT_EQ(second.model, estimate.output);
  EXPECT_EQ(second.fit_iterations, kSecondStructureFitIterations);
  EXPECT_EQ(second.output, c.dir + "/structure.h5");
  EXPECT_EQ(second.structure, first.structure);
  EXPECT_EQ(second.initial_states, first.initial_states);
  const StructureSummary s2 = RunStructureOnManeuvers(second, testing_aero::Baseline(), c.archive);
  EXPECT_NE(s2.linearisation_point.find("estimates of " + estimate.output), std::string::npos)
      << s2.linearisation_point;
  EXPECT_LE(s2.fit_iterations, kSecondStructureFitIterations);
  EXPECT_EQ(s2.selected, s1.selected);
  const StructureArtifact a = ReadStructureArtifact(second.output);
  EXPECT_NE(a.linearisation_point.find(estimate.output), std::string::npos);
}

// The fit with every candidate free only places the linearisation point: it
// ends at fit_tolerance (relative cost decrease) before fit_iterations, and
// selects what a fit run to 1e-8 selects; a tolerance outside (0, 1) is
// refused.
TEST(Structure, EndsTheFullCandidateFitAtItsToleranceAndSelectsAsALongerFit) {
  Case c = MakeCase();
  StructureOptions loose = Options(c), full = Options(c);
  full.fit_tolerance = 1e-8;
  const StructureSummary a = RunStructureOnManeuvers(loose, testing_aero::Baseline(), c.archive);
  const StructureSummary b = RunStructureOnManeuvers(full, testing_aero::Baseline(), c.archive);
  EXPECT_LT(a.fit_iterations, b.fit_iterations);
  EXPECT_EQ(a.selected, b.selected);
  std::string error;
  loose.fit_tolerance = 0.0;
  EXPECT_FALSE(loose.IsValid(&error));
  EXPECT_NE(error.find("fit_tolerance"), std::string::npos) << error;
}

// On the twin-jet archive of `aeroid simulate` (light turbulence, sensors off
// the CG; 4 maneuvers, 20 s each, seed 1), with the default criterion,
// colored_t. BICe, the default before it, missed CD.CD0 (truth 0.006) and
// added a spurious Cl_stab.Clb (2.41 coloured bounds from zero, 9.37 white).
// The linearisation at a model artifact is at the estimate of the selection
// on these same maneuvers: at an estimate from another 2 x 10 s (3
// iterations, tau 0.05 s) the cost on these was 5 times the stage's own fit
// (228231 against 42797), the residuals were mostly model error, and the
// coloured bounds rightly found Cl_stab.Clp and CL.alpha[1] insignificant.
TEST(Structure, RecoversWhichTermsOfASyntheticIncrementArePresent) {
  Case c = MakeCase();
  StructureOptions options = Options(c);
  options.output = c.dir + "/structure.h5";
  std::string error;
  ASSERT_TRUE(options.IsValid(&error)) << error;
  const StructureSummary s =
      RunStructureOnManeuvers(options, testing_aero::Baseline(), std::move(c.archive));
  EXPECT_EQ(s.maneuvers, 4);
  EXPECT_EQ(s.candidates, 15);
  ASSERT_EQ(s.selection.equations.size(), 6u);
  EXPECT_TRUE(s.selection.all_proven);
  EXPECT_EQ(s.selected, kTrueTerms) << s.FullReport();
  for (const EquationSelection& e : s.selection.equations) {
    EXPECT_EQ(e.choice.criterion, options.recommend) << e.name;
    // Every size is exact here: the best subset of each size is proven.
    for (const auto& size : e.search.sizes) EXPECT_TRUE(size.proven_optimal) << e.name;
  }

  EXPECT_TRUE(CheckArtifactAgainstSchema(options.output,
                                         testing::SourcePath("schemas/structure.schema.toml"))
                  .empty());
  const StructureArtifact a = ReadStructureArtifact(options.output);
  EXPECT_EQ(a.selected, kTrueTerms);
  EXPECT_EQ(a.maneuvers, 4);
  ASSERT_EQ(a.equations.size(), s.selection.equations.size());
  for (size_t e = 0; e < a.equations.size(); ++e) {
    const EquationSelection& back = a.equations[e];
    const EquationSelection& run = s.selection.equations[e];
    EXPECT_EQ(back.name, run.name);
    EXPECT_EQ(back.choice.recommended_size, run.choice.recommended_size);
    EXPECT_EQ(back.choice.colored_t_size, run.choice.colored_t_size);
    EXPECT_EQ(back.choice.bic_effective_size, run.choice.bic_effective_size);
    EXPECT_EQ(back.choice.disagreement, run.choice.disagreement);
    EXPECT_EQ(back.RecommendedTerms(), run.RecommendedTerms());
    ASSERT_EQ(back.search.sizes.size(), run.search.sizes.size());
    for (size_t k = 0; k < run.search.sizes.size(); ++k) {
      EXPECT_EQ(back.search.sizes[k].best.front().columns,
                run.search.sizes[k].best.front().columns);
      EXPECT_DOUBLE_EQ(back.choice.rows[k].rss, run.choice.rows[k].rss);
      EXPECT_EQ(back.choice.rows[k].weakest, run.choice.rows[k].weakest);
      EXPECT_EQ(back.choice.rows[k].weakest_t_colored, run.choice.rows[k].weakest_t_colored);
      EXPECT_EQ(back.choice.rows[k].weakest_t_white, run.choice.rows[k].weakest_t_white);
      EXPECT_EQ(back.choice.rows[k].bic_effective, run.choice.rows[k].bic_effective);
    }
  }
  EXPECT_NE(a.report.find("recommended"), std::string::npos);

  // The estimate stage takes the selection as its free-parameter set.
  const EstimateOptions estimate = EstimateOnSelection(c, options, 3);
  ASSERT_TRUE(estimate.IsValid(&error)) << error;
  const EstimateSummary e =
      RunEstimateOnManeuvers(estimate, testing_aero::Baseline(),
                             testing_aero::SyntheticArchive(TruthModel(), 4, 20.0));
  ASSERT_EQ(e.parameters.size(), kTrueTerms.size() + 1);  // and K_e
  for (size_t j = 0; j < kTrueTerms.size(); ++j) EXPECT_EQ(e.parameters[j].name, kTrueTerms[j]);

  // Linearised at that model artifact's estimates (no further fit), the
  // structure is the same.
  StructureOptions again = Options(c);
  again.model = estimate.output;
  again.fit_iterations = 0;
  const StructureSummary s2 =
      RunStructureOnManeuvers(again, testing_aero::Baseline(),
                              testing_aero::SyntheticArchive(TruthModel(), 4, 20.0));
  EXPECT_NE(s2.linearisation_point.find(estimate.output), std::string::npos);
  EXPECT_LT(s2.cost, s.cost * 1.5);
  EXPECT_EQ(s2.selected, kTrueTerms) << s2.FullReport();
}

// The default criterion (colored_t) recovers the truth whatever the
// archive's size. BICe, the default before it, added a spurious Cl_stab.Clb
// at 3, 6 and 8 maneuvers, and at 3 also a spurious CY.CYb and missed CD.CD0.
TEST(Structure, ColoredTRecoversTheTrueTermsFromThreeSixAndEightManeuvers) {
  for (int count : {3, 6, 8}) {
    Case c = MakeCase();
    c.archive = testing_aero::SyntheticArchive(TruthModel(), count, 20.0);
    const StructureSummary s =
        RunStructureOnManeuvers(Options(c), testing_aero::Baseline(), std::move(c.archive));
    EXPECT_EQ(s.selected, kTrueTerms) << count << " maneuvers\n" << s.FullReport();
  }
}

// Instrument biases shared by every maneuver (instrument_biases) are held in
// every model as K_e is: forced into every subset, recorded as forced
// columns, never selected. On an archive whose airspeed reads 3 m/s high and
// no calibration says so, the stage selects the true terms with the airspeed
// bias free; held at zero, the bias is taken up by the candidates (as on the
// twin-jet in strong turbulence, where the kinematic stage's airspeed bias
// came out 7-9 m/s off: a spurious Cm.de, CY.beta and CL.q).
TEST(Structure, HoldsAnInstrumentBiasInEveryModelAndNeverSelectsIt) {
  Case c = MakeCase();
  const std::vector<Maneuver> biased = testing_aero::SyntheticArchive(
      TruthModel(), 4, 20.0,
      [](toml::table* t) { testing::SetConfig(t, "bias", "airspeed", toml::value<double>(3.0)); });
  StructureOptions options = Options(c);
  options.instrument_biases = {"airspeed"};
  options.output = c.dir + "/structure.h5";
  std::string error;
  ASSERT_TRUE(options.IsValid(&error)) << error;
  const StructureSummary freed = RunStructureOnManeuvers(options, testing_aero::Baseline(), biased);
  EXPECT_EQ(freed.selected, kTrueTerms) << freed.FullReport();
  const StructureArtifact a = ReadStructureArtifact(options.output);
  const auto at = std::find(a.column_names.begin(), a.column_names.end(), "bias.airspeed");
  ASSERT_NE(at, a.column_names.end());
  EXPECT_EQ(a.column_equations[at - a.column_names.begin()], "forced");
  EXPECT_EQ(a.selected, kTrueTerms);

  const StructureSummary held =
      RunStructureOnManeuvers(Options(c), testing_aero::Baseline(), biased);
  // Held, it missed CL.alpha[1] and added CY.CYb and Cm.Cmde (cost 30761
  // against 28553 freed).
  EXPECT_NE(held.selected, kTrueTerms) << held.FullReport();
  EXPECT_GT(held.cost, freed.cost);

  options.instrument_biases = {"nz"};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("nz"), std::string::npos) << error;
}

TEST(Structure, TheAnalystsSizeOverrulesTheCriterionAndIsRecorded) {
  Case c = MakeCase();
  c.archive.resize(2);
  StructureOptions options = Options(c);
  options.equations = {"Cm", "CL"};
  options.sizes = {"Cm=1"};
  options.whole_problem = true;
  const StructureSummary s =
      RunStructureOnManeuvers(options, testing_aero::Baseline(), std::move(c.archive));
  ASSERT_EQ(s.selection.equations.size(), 3u);
  // The whole-problem search over both equations' 8 candidates comes last.
  EXPECT_EQ(s.selection.equations[2].name, "all");
  EXPECT_EQ(s.selection.equations[2].search.candidates.size(), 8u);
  const EquationSelection& cm = s.selection.equations[1];
  EXPECT_EQ(cm.name, "Cm");
  EXPECT_EQ(cm.choice.recommended_size, 1);
  EXPECT_EQ(cm.choice.criterion, "analyst");
  EXPECT_NE(cm.choice.reason.find("Cm=1"), std::string::npos);
  // Equations not searched keep all their parameters.
  for (const char* kept : {"CD.CD0", "CD.CDde", "CY.CYb", "Cl_stab.Clb", "Cn_stab.Cnr"})
    EXPECT_NE(std::find(s.selected.begin(), s.selected.end(), kept), s.selected.end()) << kept;
}

TEST(Structure, GivesTheSameNumbersWhateverTheThreadCount) {
  Case c = MakeCase();
  c.archive.resize(3);
  std::vector<StructureSummary> runs;
  for (int threads : {1, 2}) {
    StructureOptions options = Options(c);
    options.num_threads = threads;
    runs.push_back(RunStructureOnManeuvers(options, testing_aero::Baseline(), c.archive));
  }
  EXPECT_EQ(runs[0].cost, runs[1].cost);
  EXPECT_EQ(runs[0].selected, runs[1].selected);
  ASSERT_EQ(runs[0].selection.equations.size(), runs[1].selection.equations.size());
  for (size_t e = 0; e < runs[0].selection.equations.size(); ++e) {
    const auto& a = runs[0].selection.equations[e].choice.rows;
    const auto& b = runs[1].selection.equations[e].choice.rows;
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].rss, b[k].rss);
      EXPECT_EQ(a[k].cv, b[k].cv);
    }
  }
}

// A CL(alpha) spline with a knot at 10 deg, beyond the archive's envelope
// (all but a few of its samples below it) and where the truth is zero: the search
// leaves that knot out, and held at zero it still holds the spline's end.
// With keep_knots_beyond_envelope (the default) the kept term keeps it, the
// summary and the artifact name it, and the estimate stage estimates it; off,
// the selection is the search's alone.
TEST(Structure, AKeptSplineKeepsItsKnotsBeyondTheFlownEnvelope) {
  std::string toml = kCandidateToml;
  const std::string from = "alpha = {values = [0, 3, 6], unit = \"deg\"}";
  toml.replace(toml.find(from), from.size(), "alpha = {values = [0, 3, 6, 10], unit = \"deg\"}");
  IncrementModel truth = LoadModelStructureString(toml, "candidates");
  std::vector<double> v(truth.parameter_count(), 0.0);
  for (const auto& [name, value] : kTrueValues) v[*truth.FindParameter(name)] = value;
  truth.SetParameterValues(v);
  Case c = MakeCase();
  std::ofstream(c.structure) << toml;
  StructureOptions off = Options(c);
  off.keep_knots_beyond_envelope = false;
  const StructureSummary s_off = RunStructureOnManeuvers(
      off, testing_aero::Baseline(), testing_aero::SyntheticArchive(truth, 4, 20.0));
  auto has = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  EXPECT_TRUE(has(s_off.selected, "CL.alpha[1]")) << s_off.FullReport();
  EXPECT_FALSE(has(s_off.selected, "CL.alpha[3]")) << s_off.FullReport();
  EXPECT_TRUE(s_off.kept_beyond_envelope.empty());

  StructureOptions on = Options(c);
  on.output = c.dir + "/structure.h5";
  const StructureSummary s = RunStructureOnManeuvers(
      on, testing_aero::Baseline(), testing_aero::SyntheticArchive(truth, 4, 20.0));
  EXPECT_TRUE(has(s.selected, "CL.alpha[3]")) << s.FullReport();
  EXPECT_TRUE(has(s.kept_beyond_envelope, "CL.alpha[3]")) << s.FullReport();
  for (const std::string& n : s.kept_beyond_envelope) {
    EXPECT_FALSE(has(s_off.selected, n)) << n;  // only what the search left out
    EXPECT_EQ(n.rfind("CL.alpha[", 0), 0u) << n;  // of a kept spline: no constant
  }
  // Every other name is the search's choice.
  std::vector<std::string> rest;
  for (const std::string& n : s.selected)
    if (!has(s.kept_beyond_envelope, n)) rest.push_back(n);
  EXPECT_EQ(rest, s_off.selected);
  EXPECT_NE(s.BriefReport().find("beyond the flown envelope (alpha"), std::string::npos)
      << s.BriefReport();
  EXPECT_TRUE(CheckArtifactAgainstSchema(on.output,
                                         testing::SourcePath("schemas/structure.schema.toml"))
                  .empty());
  const StructureArtifact a = ReadStructureArtifact(on.output);
  EXPECT_EQ(a.kept_beyond_envelope, s.kept_beyond_envelope);
  EXPECT_EQ(a.envelope, s.envelope);
  EXPECT_EQ(a.selected, s.selected);

  EstimateOptions estimate = EstimateOnSelection(c, on, 3);
  const EstimateSummary e = RunEstimateOnManeuvers(
      estimate, testing_aero::Baseline(), testing_aero::SyntheticArchive(truth, 4, 20.0));
  // The estimate marks it as the spline's extrapolation, and only the knots
  // beyond the envelope.
  const std::vector<bool> beyond_knot = [&] {
    std::vector<bool> b;
    for (const EstimateParameter& p : e.parameters) b.push_back(p.beyond_envelope);
    return b;
  }();
  for (size_t j = 0; j < e.parameters.size(); ++j) {
    const std::string& n = e.parameters[j].name;
    EXPECT_EQ(beyond_knot[j], has(s.kept_beyond_envelope, n) ||
                                  (n.rfind("CL.alpha[", 0) == 0 && e.parameters[j].beyond_envelope))
        << n;
    if (n.rfind("CL.alpha[", 0) != 0) EXPECT_FALSE(beyond_knot[j]) << n;
  }
  const auto it = std::find_if(e.parameters.begin(), e.parameters.end(),
                               [](const auto& p) { return p.name == "CL.alpha[3]"; });
  ASSERT_NE(it, e.parameters.end());
  EXPECT_TRUE(it->beyond_envelope);
  EXPECT_NE(e.BriefReport().find("beyond the flown envelope (alpha"), std::string::npos)
      << e.BriefReport();
  const ModelArtifact model = ReadModelArtifact(estimate.output);
  const int index = static_cast<int>(it - e.parameters.begin());
  EXPECT_NE(std::find(model.beyond_envelope.begin(), model.beyond_envelope.end(), index),
            model.beyond_envelope.end());
  EXPECT_EQ(model.envelope, e.envelope);
  EXPECT_TRUE(CheckArtifactAgainstSchema(estimate.output,
                                         testing::SourcePath("schemas/model.schema.toml"))
                  .empty());
}

TEST(Structure, RejectsBadOptionsWithClearMessages) {
  StructureOptions o;
  o.structure = "x.toml";
  std::string error;
  ASSERT_TRUE(o.IsValid(&error)) << error;
  o.equations = {"CL", "Cx"};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("'Cx'"), std::string::npos) << error;
  o.equations = {};
  o.sizes = {"CL:4"};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("EQUATION=SIZE"), std::string::npos) << error;
  o.sizes = {};
  o.tau_s = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("tau_s"), std::string::npos) << error;
  o.tau_s = 0.05;
  o.recommend = "aic";
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("aic"), std::string::npos) << error;
  o.recommend = "colored_t";
  o.colored_t_min = -1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("colored_t_min"), std::string::npos) << error;
  o.colored_t_min = 3.0;
  o.envelope_tail_share = 0.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("envelope_tail_share"), std::string::npos) << error;
  o.envelope_tail_share = 0.005;
  o.recommend = "cv";
  o.output_biases = {"nz"};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("nz"), std::string::npos) << error;

  // A size beyond the equation's candidates, and a missing structure file.
  Case c = MakeCase();
  c.archive.resize(1);
  StructureOptions options = Options(c);
  options.sizes = {"Cn_stab=5"};
  try {
    RunStructureOnManeuvers(options, testing_aero::Baseline(), c.archive);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Cn_stab=5"), std::string::npos) << e.what();
  }
  options.sizes = {};
  options.structure = c.dir + "/absent.toml";
  EXPECT_THROW(RunStructureOnManeuvers(options, testing_aero::Baseline(), c.archive), InputError);
  StructureOptions no_maneuvers = Options(c);
  EXPECT_THROW(RunStructure(no_maneuvers, testing_aero::Baseline()), InputError);
}

}  // namespace
}  // namespace aeroid
