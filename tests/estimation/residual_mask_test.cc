// Both estimation problems say which residual rows are real measurements and
// how the rows are laid out (the bounds count N and estimate each channel's
// residual autocorrelation from this): a missing sample is a zero row marked
// unmeasured, every other row is marked measured.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "estimation/aero_problem.h"
#include "estimation/aero_test_case.h"
#include "estimation/kinematic_data.h"
#include "estimation/kinematic_problem.h"
#include "estimation/kinematic_test_case.h"

namespace aeroid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(AeroProblem, MarksTheRowsOfMissingMeasurementsAsNotMeasured) {
  std::vector<Maneuver> ms = testing_aero::SyntheticArchive(1, 5.0);
  Eigen::VectorXd& q = ms[0].channels.at("q");
  Eigen::VectorXd& theta = ms[0].channels.at("theta");
  for (int i : {3, 17, 40}) q[i] = kNaN;
  for (int i : {17, 60}) theta[i] = kNaN;
  AeroProblemConfig config;
  const auto weights = ChannelWeights(ms, config, {});
  const Aircraft ac = testing_aero::Baseline();
  std::vector<FilterData> data = {MakeFilterData(ms[0], ac, config, weights)};
  const FilterData d = data[0];
  AeroProblem problem(ac, testing_aero::StructureWithZeros(), std::move(data), config);
  const MultiManeuverEstimate est = problem.InitialEstimate();
  const int nout = static_cast<int>(d.fitted.size());
  for (bool jac : {false, true}) {
    ManeuverResiduals r;
    ASSERT_TRUE(problem.Evaluate(0, est.global, est.local[0], jac, &r));
    EXPECT_EQ(r.channels_per_sample, nout);
    ASSERT_EQ(static_cast<Eigen::Index>(r.measured.size()), r.residuals.size());
    int missing = 0;
    for (int i = 0; i < d.num_samples(); ++i)
      for (int j = 0; j < nout; ++j) {
        const int row = i * nout + j;
        const bool real = std::isfinite(d.measured(static_cast<int>(d.fitted[j]), i));
        EXPECT_EQ(r.measured[row], real) << "sample " << i << " output " << j;
        if (!real) {
          ++missing;
          EXPECT_EQ(r.residuals[row], 0.0);
        }
      }
    EXPECT_EQ(missing, 5);
    EXPECT_EQ(r.num_measured(), static_cast<int>(r.residuals.size()) - 5);
  }
}

TEST(KinematicProblem, MarksTheRowsOfMissingMeasurementsAsNotMeasured) {
  std::vector<KinematicData> data = {
      KinematicDataFromManeuver(testing_kin::Maneuvers(testing_kin::Config(1), 4.0)[0],
                                {"airspeed", "alpha", "beta", "theta"}, false)};
  const int alpha = 1;  // kinematic output index
  for (int i : {5, 9}) data[0].outputs(i, alpha) = kNaN;
  KinematicLayout layout;
  layout.global = Eigen::VectorXd::Zero(kin::kNumGlobal);
  layout.free_global = {FindKinematicGlobal("b_alpha")};
  layout.free_local = {0, 1, 2};
  Eigen::VectorXd l = Eigen::VectorXd::Zero(kin::kNumLocal);
  l.head<kKinStates>() = KinematicStateFromMeasurements(data[0], 0);
  layout.local = {l};
  KinematicNoise noise;
  noise.output_rms = {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5};
  noise.input_rms = {0.02, 0.02, 0.02, 0.0005, 0.0005, 0.0005};
  noise.initial_sigma = {0.5, 0.5, 0.5, 0.01, 0.01, 0.01, 1.0};
  KinematicProblem problem(&data, layout, noise, {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5});
  const MultiManeuverEstimate est = problem.InitialEstimate();
  const std::vector<int>& ch = problem.channels(0);
  const int nc = static_cast<int>(ch.size());
  ASSERT_EQ(nc, 4);
  for (bool jac : {false, true}) {
    ManeuverResiduals r;
    ASSERT_TRUE(problem.Evaluate(0, est.global, est.local[0], jac, &r));
    EXPECT_EQ(r.channels_per_sample, nc);
    ASSERT_EQ(static_cast<Eigen::Index>(r.measured.size()), r.residuals.size());
    for (int i = 0; i < data[0].n; ++i)
      for (int c = 0; c < nc; ++c) {
        const bool missing = ch[c] == alpha && (i == 5 || i == 9);
        EXPECT_EQ(r.measured[i * nc + c], !missing) << "sample " << i << " channel " << c;
        if (missing) {
          EXPECT_EQ(r.residuals[i * nc + c], 0.0);
        }
      }
    EXPECT_EQ(r.num_measured(), static_cast<int>(r.residuals.size()) - 2);
  }
}

}  // namespace
}  // namespace aeroid
