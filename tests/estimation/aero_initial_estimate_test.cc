// AeroProblem::InitialEstimate, the start of every estimate and of the
// structure stage's fit: each global starts at its documented value (the
// increment parameters at the structure's, K_e at the aircraft's, the
// instrument biases at zero: what the calibration left is not known), never at
// whatever the memory held. Before, the biases were left uninitialised, and
// the structure stage with instrument_biases saw the filter diverge on every
// maneuver of the twin-jet archive.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "estimation/aero_problem.h"
#include "estimation/aero_test_case.h"

namespace aeroid {
namespace {

TEST(AeroInitialEstimate, StartsTheInstrumentBiasesAtZeroWhateverTheHeapHeld) {
  const std::vector<Maneuver> ms = testing_aero::SyntheticArchive(1, 4.0);
  AeroProblemConfig config;
  config.instrument_biases = {"airspeed", "alpha", "theta"};
  const Aircraft aircraft = testing_aero::Baseline();
  std::vector<FilterData> data;
  data.push_back(MakeFilterData(ms[0], aircraft, config, ChannelWeights(ms, config, {})));
  const IncrementModel model = testing_aero::StructureWithZeros();
  const AeroProblem problem(aircraft, model, std::move(data), config);
  const std::vector<std::string> names = problem.GlobalNames();
  ASSERT_EQ(names.size(), model.FreeParameters().size() + 1 + 3);  // increment, K_e, biases
  for (int trial = 0; trial < 10; ++trial) {
    {
      // Freed blocks of the estimate's size, full of NaN, for the allocator
      // to hand out again.
      std::vector<Eigen::VectorXd> poison;
      for (int k = 0; k < 8; ++k)
        poison.push_back(Eigen::VectorXd::Constant(problem.num_global(),
                                                   std::numeric_limits<double>::quiet_NaN()));
    }
    const MultiManeuverEstimate e = problem.InitialEstimate();
    ASSERT_EQ(e.global.size(), static_cast<Eigen::Index>(names.size()));
    for (size_t j = 0; j < names.size(); ++j) {
      const double v = e.global[static_cast<Eigen::Index>(j)];
      if (names[j].rfind("bias.", 0) == 0)
        EXPECT_EQ(v, 0.0) << names[j] << " starts at " << v;
      else if (names[j] == "K_e")
        EXPECT_EQ(v, std::clamp(aircraft.engine_scale, 1e-3, 1.0));
      else
        EXPECT_EQ(v, model.parameter_values()[*model.FindParameter(names[j])]) << names[j];
    }
  }
}

}  // namespace
}  // namespace aeroid
