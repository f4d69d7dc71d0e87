// The export program of an increment against IncrementModel::Evaluate +
// ToBodyAxes, inside and outside the knots, in both Mach regimes.
#include "archive/increment_program.h"

#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "archive/archive_test_model.h"
#include "archive/daveml_export.h"
#include "model/daveml_model.h"
#include "model/model_structure.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

// A point with every variable over a range wider than the knots (so the
// clamped and linear extrapolation are exercised).
std::vector<double> WidePoint(const std::vector<IncrementVariable>& vars, std::mt19937_64* rng) {
  std::vector<double> x;
  for (IncrementVariable v : vars) {
    double lo = -0.6, hi = 0.6;  // angles beyond +-20 deg, rates
    if (v == IncrementVariable::kMach) lo = 0.1, hi = 1.0;
    if (v == IncrementVariable::kAirspeed) lo = 40.0, hi = 300.0;
    if (v == IncrementVariable::kQbar) lo = 1e3, hi = 5e4;
    if (v == IncrementVariable::kGear) lo = 0.0, hi = 1.0;
    x.push_back(std::uniform_real_distribution<double>(lo, hi)(*rng));
  }
  return x;
}

TEST(IncrementProgram, GivesTheModelsBodyCoefficientsAt10000PointsInAndOutsideTheKnots) {
  const IncrementModel model = testing::RichModel(7);
  const IncrementProgram p = BuildIncrementProgram(model, model.parameter_values());
  ASSERT_EQ(p.program.outputs.size(), 6u);
  std::mt19937_64 rng(11);
  int low = 0, outside = 0;
  double worst = 0.0, largest = 0.0;
  for (int k = 0; k < 10000; ++k) {
    std::vector<double> x = WidePoint(p.variables, &rng);
    if (k % 97 == 0)  // exactly on knots and on the switch too
      for (size_t i = 0; i < x.size(); ++i) {
        if (p.variables[i] == IncrementVariable::kMach) x[i] = k % 2 ? 0.3 : 0.4;
        if (p.variables[i] == IncrementVariable::kAlpha) x[i] = 0.0872664625997164788;
      }
    const std::vector<double> got = EvaluateProgramOutputs(p.program, x);
    const std::array<double, 6> want =
        EvaluateIncrementBody(model, model.parameter_values(), p.variables, x);
    for (int r = 0; r < 6; ++r) {
      worst = std::max(worst, std::abs(got[r] - want[r]));
      largest = std::max(largest, std::abs(want[r]));
    }
    for (size_t i = 0; i < x.size(); ++i) {
      if (p.variables[i] == IncrementVariable::kMach && x[i] <= 0.3) ++low;
      if (p.variables[i] == IncrementVariable::kAlpha && std::abs(x[i]) > 0.35) ++outside;
    }
  }
  std::cout << "worst |difference| " << worst << " over coefficients up to " << largest << "\n";
  EXPECT_LE(worst, 1e-12);
  EXPECT_GT(largest, 1e-2);  // the coefficients are not all zero
  EXPECT_GT(low, 1000);      // both regimes seen
  EXPECT_GT(outside, 3000);  // extrapolation seen
}

TEST(IncrementProgram, ReadsOnlyThePrimaryVariablesTheModelNeeds) {
  const IncrementModel model = testing::RichModel(1);
  const IncrementProgram p = BuildIncrementProgram(model, model.parameter_values());
  std::vector<std::string> names;
  for (const ProgramInput& in : p.program.inputs) names.push_back(in.name);
  EXPECT_EQ(names, (std::vector<std::string>{"alpha", "beta", "mach", "qbar", "airspeed", "p", "q",
                                             "r", "delta_e", "delta_a", "delta_r", "gear"}));
}

TEST(IncrementProgram, LeavesOutStepsNoOutputReads) {
  // A zero term reads nothing: its spline weights need not be computed.
  IncrementModel model = testing::RichModel(3);
  std::vector<double> values = model.parameter_values();
  for (int j = 0; j < model.parameter_count(); ++j)
    if (model.parameter_names()[j].rfind("CY.beta", 0) == 0) values[j] = 0.0;
  const IncrementProgram p = BuildIncrementProgram(model, values);
  for (const ProgramStep& s : p.program.steps)
    EXPECT_EQ(s.description.find("beta spline"), std::string::npos) << s.name;
}

}  // namespace
}  // namespace aeroid

namespace aeroid {
namespace {

TEST(IncrementProgram, CarriesThePapersTable5ModelThroughItsDaveMlForm) {
  IncrementModel model =
      LoadModelStructure(testing::SourcePath("workflows/structures/f14_table5.toml"));
  std::mt19937 values_rng(5);
  std::vector<double> values(model.parameter_count());
  for (double& v : values) v = std::uniform_real_distribution<double>(-0.05, 0.05)(values_rng);
  const IncrementProgram p = BuildIncrementProgram(model, values);
  std::mt19937_64 rng(3);
  const DaveMlModel dml = ParseDaveMl(
      IncrementDaveMl(p.program, ExportHeader{"F-14", "x", "2026-01-01"}, {}), "f14 export");
  double worst = 0.0, largest = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const std::vector<double> x = WidePoint(p.variables, &rng);
    const std::array<double, 6> want = EvaluateIncrementBody(model, values, p.variables, x);
    const std::vector<double> got = EvaluateProgramOutputs(p.program, x);
    std::vector<double> in(dml.num_inputs()), out(dml.num_outputs());
    for (size_t i = 0; i < x.size(); ++i) in[dml.InputIndex(p.program.inputs[i].name)] = x[i];
    dml.Evaluate(in.data(), out.data());
    for (int r = 0; r < 6; ++r) {
      worst = std::max({worst, std::abs(got[r] - want[r]),
                        std::abs(out[dml.OutputIndex(p.program.outputs[r])] - want[r])});
      largest = std::max(largest, std::abs(want[r]));
    }
  }
  std::cout << model.parameter_count() << " parameters, " << p.program.steps.size()
            << " steps; worst |difference| " << worst << " over coefficients up to " << largest
            << "\n";
  EXPECT_LE(worst, 1e-12);
  EXPECT_GT(largest, 1e-2);
}

}  // namespace
}  // namespace aeroid
