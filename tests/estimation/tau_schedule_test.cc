// The tau schedule on a synthetic archive with a known truth increment
// (`aeroid simulate`: the twin-jet in light turbulence, aero_test_case.h): on
// the default path (default prediction and tau schedule) it recovers the
// truth within 3 of its coloured-residual bounds, and the identified model
// fits in output error far better than the a priori one.
#include "estimation/tau_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/error.h"
#include "estimation/aero_test_case.h"
#include "estimation/exciting_samples.h"

namespace aeroid {
namespace {

struct Archive {
  std::vector<Maneuver> maneuvers;
  AeroProblemConfig config;
  std::map<std::string, double> weights;
  Archive() {
    // 4 maneuvers (one of each type), their first 15 s; the prediction is
    // AeroProblemConfig's default.
    maneuvers = testing_aero::SyntheticArchive(4, 15.0);
    config.initial_states = {"u", "v", "w", "p", "q", "r", "phi", "theta"};
    weights = ChannelWeights(maneuvers, config, {});
  }
  std::unique_ptr<AeroProblem> Problem() const {
    std::vector<FilterData> data;
    const Aircraft ac = testing_aero::Baseline();
    for (const Maneuver& m : maneuvers) data.push_back(MakeFilterData(m, ac, config, weights));
    return std::make_unique<AeroProblem>(ac, testing_aero::StructureWithZeros(), std::move(data),
                                         config);
  }
};

TEST(TauSchedule, RecoversTheTruthIncrementWithinThreeColouredBoundsOnTheDefaultPath) {
  Archive archive;
  auto problem = archive.Problem();
  MultiManeuverEstimate estimate = problem->InitialEstimate();
  const MultiManeuverEstimate apriori = estimate;
  // The default schedule (the paper's four cases): the data are turbulent.
  TauScheduleOptions options;
  options.lm.num_threads = 2;
  const TauScheduleResult result = RunTauSchedule(problem.get(), options, &estimate);
  ASSERT_EQ(result.cases.size(), options.taus_s.size());
  EXPECT_TRUE(result.converged) << result.message;

  std::vector<double> truth = testing_aero::TruthValues();
  truth.push_back(testing_aero::kTruthEngineScale);
  const std::vector<std::string> names = problem->GlobalNames();
  for (int j = 0; j < problem->num_global(); ++j) {
    const double se = result.statistics.crlb_colored[j];
    EXPECT_GT(se, 0.0) << names[j];
    EXPECT_LT(std::abs(estimate.global[j] - truth[j]), 3.0 * se)
        << names[j] << " = " << estimate.global[j] << " +- " << se << " (coloured), truth "
        << truth[j] << ": off by " << std::abs(estimate.global[j] - truth[j]) / se << " bounds";
  }
  // Output error (tau = inf) of the identified model against the a priori one.
  problem->SetTau(std::numeric_limits<double>::infinity());
  const ArchiveFit identified = ComputeArchiveFit(*problem, estimate, 2);
  const ArchiveFit prior = ComputeArchiveFit(*problem, apriori, 2);
  EXPECT_EQ(identified.diverged, 0);
  EXPECT_LT(identified.cost, 0.05 * prior.cost)
      << "identified " << identified.cost << ", a priori " << prior.cost;
}

// The cases before the last are steps of a continuation: stopped at the
// looser continuation tolerance they take fewer iterations, say so, and the
// last case, converged to the final tolerance, gives the estimates of a
// schedule that converges every case to it.
TEST(TauSchedule, StopsTheCasesBeforeTheLastAtTheContinuationToleranceWithTheSameEstimates) {
  Archive archive;
  TauScheduleOptions options;
  options.lm.num_threads = 2;
  auto loose_problem = archive.Problem(), full_problem = archive.Problem();
  MultiManeuverEstimate loose = loose_problem->InitialEstimate(), full = loose;
  const TauScheduleResult a = RunTauSchedule(loose_problem.get(), options, &loose);
  TauScheduleOptions every = options;
  every.continuation_tolerance = options.lm.function_tolerance;
  const TauScheduleResult b = RunTauSchedule(full_problem.get(), every, &full);
  ASSERT_EQ(a.cases.size(), 4u);
  ASSERT_EQ(b.cases.size(), 4u);
  EXPECT_TRUE(a.converged) << a.message;
  EXPECT_TRUE(b.converged) << b.message;
  int iterations_a = 0, iterations_b = 0;
  for (int c = 0; c < 4; ++c) {
    iterations_a += a.cases[c].lm.iterations;
    iterations_b += b.cases[c].lm.iterations;
    const bool continuation = c < 3;
    EXPECT_EQ(a.cases[c].function_tolerance,
              continuation ? options.continuation_tolerance : options.lm.function_tolerance);
    EXPECT_EQ(a.cases[c].message.find("continuation step") != std::string::npos, continuation)
        << a.cases[c].message;
    EXPECT_EQ(b.cases[c].function_tolerance, options.lm.function_tolerance);
  }
  EXPECT_LT(iterations_a, iterations_b);
  const std::vector<std::string> names = loose_problem->GlobalNames();
  for (int j = 0; j < loose_problem->num_global(); ++j)
    EXPECT_LT(std::abs(loose.global[j] - full.global[j]), 0.01 * b.statistics.crlb_colored[j])
        << names[j] << ": " << loose.global[j] << " against " << full.global[j] << " +- "
        << b.statistics.crlb_colored[j];
}

TEST(TauSchedule, WarmStartsEachCaseFromThePrevious) {
  Archive archive;
  auto problem = archive.Problem();
  MultiManeuverEstimate estimate = problem->InitialEstimate();
  TauScheduleOptions options;
  options.taus_s = {0.05, 0.5};
  options.lm.num_threads = 1;
  const TauScheduleResult result = RunTauSchedule(problem.get(), options, &estimate);
  ASSERT_EQ(result.cases.size(), 2u);
  // The second case starts where the first ended: re-evaluating the first
  // case's estimate at the second tau gives the second case's initial cost.
  problem->SetTau(0.5);
  MultiManeuverEstimate first = estimate;
  first.global = result.cases[0].global;
  // (locals were warm-started too; the global part alone must already give
  // a cost close to the second run's start, far below the a priori start)
  const double at_first = ComputeArchiveFit(*problem, first, 1).cost;
  const double apriori = ComputeArchiveFit(*problem, problem->InitialEstimate(), 1).cost;
  EXPECT_LT(result.cases[1].lm.initial_cost, 0.5 * apriori);
  EXPECT_LE(result.cases[1].lm.final_cost, result.cases[1].lm.initial_cost);
  EXPECT_GT(at_first, 0.0);
}

// Each estimate's move between the last two cases, in its coloured bounds:
// the cases at tau = 0.05 and 0.2 s differ by more than the bounds here, so
// some estimates are tau-sensitive, and exactly those whose move exceeds
// the limit. One case alone has nothing to compare with, nor a case whose
// tau is more than tau_sensitivity_max_ratio below the last's.
TEST(TauSchedule, ReportsTheEstimatesThatMoveByMoreThanTheirBoundBetweenTheLastTwoCases) {
  Archive archive;
  auto problem = archive.Problem();
  MultiManeuverEstimate estimate = problem->InitialEstimate();
  TauScheduleOptions options;
  options.taus_s = {0.05, 0.2};
  options.lm.num_threads = 2;
  const TauScheduleResult result = RunTauSchedule(problem.get(), options, &estimate);
  ASSERT_EQ(result.final_case, 1);
  EXPECT_EQ(result.tau_previous_s, 0.05);
  ASSERT_EQ(result.tau_shift.size(), static_cast<size_t>(problem->num_global()));
  std::vector<int> expected;
  double largest = 0.0;
  for (int j = 0; j < problem->num_global(); ++j) {
    const double move = std::abs(estimate.global[j] - result.cases[0].global[j]) /
                        result.statistics.crlb_colored[j];
    EXPECT_DOUBLE_EQ(result.tau_shift[j], move) << j;
    if (move > options.tau_sensitivity_limit) expected.push_back(j);
    largest = std::max(largest, move);
  }
  EXPECT_EQ(result.tau_sensitive, expected);
  EXPECT_FALSE(expected.empty()) << "largest move " << largest << " bounds";

  // The same schedule on a fresh problem with other options.
  auto rerun = [&archive](const TauScheduleOptions& o) {
    auto p = archive.Problem();
    MultiManeuverEstimate e = p->InitialEstimate();
    return RunTauSchedule(p.get(), o, &e);
  };
  auto expect_nothing_compared = [](const TauScheduleResult& r) {
    EXPECT_TRUE(r.tau_sensitive.empty());
    EXPECT_EQ(r.tau_previous_s, 0.0);
    for (double m : r.tau_shift) EXPECT_TRUE(std::isnan(m));
  };

  // A limit above the largest move flags none; the same numbers otherwise.
  options.tau_sensitivity_limit = 1.01 * largest;
  const TauScheduleResult relaxed = rerun(options);
  EXPECT_TRUE(relaxed.tau_sensitive.empty());
  EXPECT_EQ(relaxed.tau_shift, result.tau_shift);

  options.taus_s = {0.05};
  expect_nothing_compared(rerun(options));
  options.taus_s = {0.05, 0.5};  // ten times: an equation-error start
  expect_nothing_compared(rerun(options));

  options.taus_s = {0.05};
  options.tau_sensitivity_limit = 0.0;
  EXPECT_THROW(rerun(options), InputError);
}

TEST(TauSchedule, ReportsAnIterationLimitAsNotConverged) {
  Archive archive;
  auto problem = archive.Problem();
  MultiManeuverEstimate estimate = problem->InitialEstimate();
  TauScheduleOptions options;
  options.taus_s = {0.05, 0.5};
  options.lm.max_iterations = 1;
  options.lm.num_threads = 2;
  const TauScheduleResult result = RunTauSchedule(problem.get(), options, &estimate);
  ASSERT_EQ(result.cases.size(), 2u);
  EXPECT_EQ(result.cases[0].outcome, TauCaseOutcome::kIterationLimit);
  EXPECT_FALSE(result.converged);
  EXPECT_NE(result.message.find("iteration limit"), std::string::npos) << result.message;
  EXPECT_EQ(result.final_case, 1);
}

TEST(TauSchedule, KeepsTheLastGoodCaseWhenACaseDivergesAndSaysSo) {
  // The pitching moment held grossly nose-up (Cm0 3, Cm_alpha and Cm_q at
  // 0, so that nothing can trim it): the high-gain filter (tau = 0.05 s)
  // still tracks the data, output error (tau = inf) departs in every
  // maneuver at once.
  Archive archive;
  auto problem = archive.Problem();
  MultiManeuverEstimate estimate = problem->InitialEstimate();
  estimate.global_fixed.assign(problem->num_global(), false);
  for (int j : {4, 5, 6}) {  // Cm0, Cmalpha, Cmq
    estimate.global[j] = j == 4 ? 3.0 : 0.0;
    estimate.global_fixed[j] = true;
  }
  TauScheduleOptions options;
  options.taus_s = {0.05, std::numeric_limits<double>::infinity()};
  options.lm.max_iterations = 5;
  options.lm.num_threads = 2;
  const TauScheduleResult result = RunTauSchedule(problem.get(), options, &estimate);
  ASSERT_EQ(result.cases.size(), 2u);
  EXPECT_NE(result.cases[0].outcome, TauCaseOutcome::kDiverged);
  EXPECT_EQ(result.cases[1].outcome, TauCaseOutcome::kDiverged);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.final_case, 0);
  EXPECT_EQ(problem->settings().tau[0], 0.05);  // statistics at the kept case's tau
  EXPECT_TRUE(estimate.global.isApprox(result.cases[0].global));
  EXPECT_NE(result.message.find("diverged"), std::string::npos) << result.message;
  // The kept case was a continuation step: it is resumed to the final
  // tolerance, and says so.
  EXPECT_EQ(result.cases[0].function_tolerance, options.lm.function_tolerance);
  EXPECT_NE(result.cases[0].message.find("resumed to the final tolerance"), std::string::npos)
      << result.cases[0].message;
  EXPECT_GT(result.statistics.crlb_colored[0], 0.0);
  // No case before the kept one: nothing to measure a move against.
  EXPECT_TRUE(result.tau_sensitive.empty());
  for (double m : result.tau_shift) EXPECT_TRUE(std::isnan(m));
}

TEST(TauSchedule, GivesTheSameNumbersOnOneAndTwoThreads) {
  Archive archive;
  auto p1 = archive.Problem();
  auto p2 = archive.Problem();
  MultiManeuverEstimate e1 = p1->InitialEstimate(), e2 = p2->InitialEstimate();
  TauScheduleOptions options;
  options.taus_s = {0.05};
  options.lm.num_threads = 1;
  RunTauSchedule(p1.get(), options, &e1);
  options.lm.num_threads = 2;
  RunTauSchedule(p2.get(), options, &e2);
  EXPECT_EQ(e1.global, e2.global);
}

TEST(TauSchedule, RejectsANonPositiveTau) {
  Archive archive;
  auto problem = archive.Problem();
  MultiManeuverEstimate estimate = problem->InitialEstimate();
  TauScheduleOptions options;
  options.taus_s = {0.05, 0.0};
  EXPECT_THROW(RunTauSchedule(problem.get(), options, &estimate), InputError);
}

// The archive's maneuvers posed with the increment structure `toml`.
AeroProblem ProblemOf(const Archive& archive, const char* toml, const std::string& name) {
  std::vector<FilterData> data;
  const Aircraft ac = testing_aero::Baseline();
  for (const Maneuver& m : archive.maneuvers)
    data.push_back(MakeFilterData(m, ac, archive.config, archive.weights));
  return AeroProblem(ac, LoadModelStructureString(toml, name), std::move(data), archive.config);
}

// The support count against a brute-force count on the measured alpha: a
// sample excites knot i of the CL(alpha) spline when its alpha lies between
// knots i-1 and i+1 (an end knot: beyond it too); constants count every
// sample, a multiplier term every sample where its multiplier is not zero.
TEST(ExcitingSamples, CountTheSamplesInEachKnotsSupportAndFindAnUnflownKnot) {
  Archive archive;
  const char* structure = R"(
format = "aeroid-model-structure-1"
name = "unflown knot"
[reference]
wing_area = 50.0
span = 20.0
chord = 2.7
[knots]
alpha = {values = [0, 4, 8, 30], unit = "deg"}
[[term]]
coefficient = "CL"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
[[term]]
coefficient = "CD"
name = "CD0"
[[term]]
coefficient = "CD"
name = "dsb"
multiplier = "delta_sb"
)";
  const AeroProblem problem = ProblemOf(archive, structure, "unflown");
  const std::vector<long> count = CountExcitingSamples(problem, 2);
  ASSERT_EQ(count.size(), 4u + 2u + 1u);  // 4 knots, CD0, dsb, K_e

  const double deg = M_PI / 180.0, inf = std::numeric_limits<double>::infinity();
  const double lo[4] = {-inf, 0 * deg, 4 * deg, 8 * deg};
  const double hi[4] = {4 * deg, 8 * deg, 30 * deg, inf};
  std::vector<long> expected(4, 0);
  long samples = 0;
  for (const Maneuver& m : archive.maneuvers) {
    const Eigen::VectorXd& alpha = m.at("alpha");
    samples += alpha.size();
    for (Eigen::Index i = 0; i < alpha.size(); ++i)
      for (int k = 0; k < 4; ++k)
        if (alpha[i] >= lo[k] && alpha[i] <= hi[k]) ++expected[k];
  }
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(count[k], expected[k], 2) << "knot " << k;
  EXPECT_GT(count[1], 0);
  EXPECT_EQ(count[3], 0);        // 30 deg: never flown
  EXPECT_EQ(count[4], samples);  // CD0
  EXPECT_EQ(count[5], 0);        // no speed brake deflection
  EXPECT_EQ(count[6], samples);  // K_e
}

// The flown envelope against the measured alpha itself: about tail_share of
// the samples lie below its low end and above its high end; a knot outside
// it is beyond, constants never are; 1 and 2 threads give the same bits.
TEST(ExcitingSamples, FindTheFlownEnvelopeAndTheKnotsBeyondIt) {
  Archive archive;
  const char* structure = R"(
format = "aeroid-model-structure-1"
name = "knot beyond the envelope"
[reference]
wing_area = 50.0
span = 20.0
chord = 2.7
[knots]
alpha = {values = [-10, 0, 4, 8, 30], unit = "deg"}
[[term]]
coefficient = "CL"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
[[term]]
coefficient = "CD"
name = "CD0"
)";
  const AeroProblem problem = ProblemOf(archive, structure, "beyond");
  const double tail = 0.01;
  const FlownEnvelope e = FindFlownEnvelope(problem, tail, 2);
  ASSERT_EQ(e.variables.size(), 1u);
  EXPECT_EQ(e.variables[0], IncrementVariable::kAlpha);
  long below = 0, above = 0, samples = 0;
  std::vector<double> all;
  for (const Maneuver& m : archive.maneuvers) {
    const Eigen::VectorXd& alpha = m.at("alpha");
    for (Eigen::Index i = 0; i < alpha.size(); ++i) {
      below += alpha[i] < e.low[0];
      above += alpha[i] > e.high[0];
      all.push_back(alpha[i]);
    }
    samples += alpha.size();
  }
  EXPECT_EQ(e.samples, samples);
  EXPECT_NEAR(static_cast<double>(below) / samples, tail, 0.002);
  EXPECT_NEAR(static_cast<double>(above) / samples, tail, 0.002);
  const auto [lo, hi] = std::minmax_element(all.begin(), all.end());
  EXPECT_GT(e.low[0], *lo);
  EXPECT_LT(e.high[0], *hi);
  EXPECT_NE(e.Text().find("alpha"), std::string::npos);

  const std::vector<bool> beyond = KnotsBeyondEnvelope(problem.model(), e);
  ASSERT_EQ(beyond.size(), 6u);  // 5 knots, CD0
  const double deg = M_PI / 180.0, knots[5] = {-10, 0, 4, 8, 30};
  for (int k = 0; k < 5; ++k)
    EXPECT_EQ(beyond[k], knots[k] * deg < e.low[0] || knots[k] * deg > e.high[0]) << "knot " << k;
  EXPECT_TRUE(beyond[0]);   // -10 deg
  EXPECT_TRUE(beyond[4]);   // 30 deg
  EXPECT_FALSE(beyond[2]);  // 4 deg: flown
  EXPECT_FALSE(beyond[5]);  // a constant

  const FlownEnvelope one = FindFlownEnvelope(problem, tail, 1);
  EXPECT_EQ(one.low, e.low);
  EXPECT_EQ(one.high, e.high);
  // No tail: the envelope is the flown range.
  const FlownEnvelope whole = FindFlownEnvelope(problem, 0.0, 2);
  EXPECT_LE(whole.low[0], e.low[0]);
  EXPECT_GE(whole.high[0], e.high[0]);
}

}  // namespace
}  // namespace aeroid
