// Air-data delays estimated in the aerodynamic mode (AeroProblemConfig::
// instrument_delays, FilterColumns::global_air_data_delays): their Jacobian
// columns against central differences (the delay line's interpolation and
// x_meas advanced by the delay), and their recovery from a turbulent archive
// whose air data lag 0.04 s, started from a calibration's late 0.06 s; one
// delay tied across the three air-data channels ("air_data").
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/numeric_diff.h"
#include "estimation/aero_problem.h"
#include "estimation/aero_test_case.h"
#include "estimation/tau_schedule.h"

namespace aeroid {
namespace {

// An AeroProblem on `ms` with the three delays free from `start`.
AeroProblem DelayProblem(const std::vector<Maneuver>& ms, std::array<double, 3> start,
                         std::vector<std::string> delays, AeroProblemConfig config = {}) {
  config.instrument_delays = std::move(delays);
  config.air_data_delay_s = start;
  const std::map<std::string, double> w = ChannelWeights(ms, config, {});
  const Aircraft aircraft = testing_aero::Baseline();
  std::vector<FilterData> data;
  for (const Maneuver& m : ms) data.push_back(MakeFilterData(m, aircraft, config, w));
  return AeroProblem(aircraft, testing_aero::StructureWithZeros(), std::move(data), config);
}

TEST(InstrumentDelays, JacobianColumnsMatchCentralDifferences) {
  std::vector<Maneuver> ms = testing_aero::SyntheticArchive(1, 4.0);
  // Sensors off the CG, so that the advance of x_meas has its lever-arm part.
  ms[0].sensors["alpha_vane"].position_body = Eigen::Vector3d(4.0, 0.0, -0.3);
  ms[0].sensors["airspeed_probe"].position_body = Eigen::Vector3d(4.3, 0.0, -0.3);
  for (FilterPrediction p : {FilterPrediction::kEuler, FilterPrediction::kRk4}) {
    AeroProblemConfig config;
    config.prediction = p == FilterPrediction::kEuler ? "euler" : "rk4";
    // Delays between whole samples (dt = 0.05 s): the interpolation is
    // smooth there.
    AeroProblem problem =
        DelayProblem(ms, {0.031, 0.043, 0.012}, {"airspeed", "alpha", "beta"}, config);
    problem.SetTau(0.4);
    ASSERT_EQ(problem.GlobalNames().back(), "delay.beta");
    MultiManeuverEstimate e = problem.InitialEstimate();
    const int ng = problem.num_global();
    for (int j = 0; j < ng - 4; ++j) e.global[j] = 0.01 * (j % 3);  // increment
    e.global[ng - 4] = 0.9;                                          // K_e
    ManeuverResiduals r;
    ASSERT_TRUE(problem.Evaluate(0, e.global, e.local[0], true, &r));
    const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
        [&](const Eigen::VectorXd& g) {
          ManeuverResiduals rx;
          EXPECT_TRUE(problem.Evaluate(0, g, e.local[0], false, &rx));
          return Eigen::VectorXd(rx.residuals);
        },
        e.global);
    EXPECT_LT(MaxRelativeError(r.jac_global, numeric), 2e-5) << config.prediction;
    for (int c = 0; c < 3; ++c)  // each delay moves the residuals
      EXPECT_GT(r.jac_global.col(ng - 3 + c).cwiseAbs().maxCoeff(), 1.0) << c;
  }
}

TEST(InstrumentDelays, RecoversTheAirDataDelayFromALateStartInTurbulence) {
  // The twin-jet archive in the demo's light turbulence with its air data
  // 0.04 s late; the estimate starts from 0.06 s (a kinematic calibration's
  // late value) with the alpha delay free. (Its four 20 s maneuvers bound
  // the beta delay only to 0.016 s: too few sideslip excitations.)
  const double truth = 0.04;
  const std::vector<Maneuver> ms =
      testing_aero::SyntheticArchive(testing_aero::TruthModel(), 4, 20.0, [&](toml::table* c) {
        testing::SetConfig(c, "sensors", "air_data_delay", toml::value<double>(truth));
      });
  AeroProblem problem = DelayProblem(ms, {truth, 0.06, truth}, {"alpha"});
  MultiManeuverEstimate e = problem.InitialEstimate();
  TauScheduleOptions schedule;
  schedule.taus_s = {0.05, 0.5, 2.0};
  const TauScheduleResult result = RunTauSchedule(&problem, schedule, &e);
  ASSERT_TRUE(result.converged) << result.message;
  const int ng = problem.num_global();
  {
    const int j = ng - 1;
    const double bound = result.statistics.crlb_colored[j];
    EXPECT_GT(bound, 0.0);
    EXPECT_LT(bound, 0.005) << problem.GlobalNames()[j] << " " << e.global[j];  // a tenth of a sample
    EXPECT_LT(std::abs(e.global[j] - truth), 3.0 * bound)
        << problem.GlobalNames()[j] << " " << e.global[j] << " +- " << bound;
  }
}

TEST(InstrumentDelays, ATiedAirDataDelayIsTheThreeChannelsDelaysMovedTogether) {
  std::vector<Maneuver> ms = testing_aero::SyntheticArchive(1, 4.0);
  ms[0].sensors["alpha_vane"].position_body = Eigen::Vector3d(4.0, 0.0, -0.3);
  ms[0].sensors["airspeed_probe"].position_body = Eigen::Vector3d(4.3, 0.0, -0.3);
  AeroProblemConfig config;
  config.prediction = "rk4";
  AeroProblem tied = DelayProblem(ms, {0.031, 0.031, 0.031}, {"air_data"}, config);
  AeroProblem apart =
      DelayProblem(ms, {0.031, 0.031, 0.031}, {"airspeed", "alpha", "beta"}, config);
  tied.SetTau(0.4);
  apart.SetTau(0.4);
  ASSERT_EQ(tied.GlobalNames().back(), "delay.air_data");
  ASSERT_EQ(tied.num_global() + 2, apart.num_global());
  MultiManeuverEstimate e = tied.InitialEstimate(), f = apart.InitialEstimate();
  const int ng = tied.num_global();
  EXPECT_EQ(e.global[ng - 1], 0.031);  // the start of its channels
  for (int j = 0; j < ng - 2; ++j) e.global[j] = f.global[j] = 0.01 * (j % 3);
  e.global[ng - 2] = f.global[ng - 2] = 0.9;  // K_e
  ManeuverResiduals rt, ra;
  ASSERT_TRUE(tied.Evaluate(0, e.global, e.local[0], true, &rt));
  ASSERT_TRUE(apart.Evaluate(0, f.global, f.local[0], true, &ra));
  // The same filter at the same delays: the same residuals, and the tied
  // column is the sum of the three channels' columns (to the central
  // difference of x_meas's advance, relative 1e-7).
  EXPECT_EQ(rt.residuals, ra.residuals);
  const Eigen::VectorXd sum = ra.jac_global.rightCols(3).rowwise().sum();
  EXPECT_LT((rt.jac_global.col(ng - 1) - sum).cwiseAbs().maxCoeff(),
            1e-6 * sum.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
      [&](const Eigen::VectorXd& g) {
        ManeuverResiduals rx;
        EXPECT_TRUE(tied.Evaluate(0, g, e.local[0], false, &rx));
        return Eigen::VectorXd(rx.residuals);
      },
      e.global);
  EXPECT_LT(MaxRelativeError(rt.jac_global, numeric), 2e-5);
}

TEST(InstrumentDelays, ATiedAirDataDelayIsRefusedBesideAChannelsOwnNamingWhy) {
  AeroProblemConfig config;
  config.instrument_delays = {"air_data", "alpha"};
  try {
    ValidateAeroProblemConfig(config, "estimate");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("air_data is one delay"), std::string::npos) << e.what();
  }
}

TEST(InstrumentDelays, RecoversOneAirDataDelayOfAllThreeChannelsInTurbulence) {
  // As above, with the airspeed late too (the archive delays all three
  // 0.04 s) and one delay for the three.
  const double truth = 0.04;
  const std::vector<Maneuver> ms =
      testing_aero::SyntheticArchive(testing_aero::TruthModel(), 4, 20.0, [&](toml::table* c) {
        testing::SetConfig(c, "sensors", "air_data_delay", toml::value<double>(truth));
      });
  AeroProblem problem = DelayProblem(ms, {0.0, 0.0, 0.0}, {"air_data"});
  MultiManeuverEstimate e = problem.InitialEstimate();
  TauScheduleOptions schedule;
  schedule.taus_s = {0.05, 0.5, 2.0};
  const TauScheduleResult result = RunTauSchedule(&problem, schedule, &e);
  ASSERT_TRUE(result.converged) << result.message;
  const int j = problem.num_global() - 1;
  const double bound = result.statistics.crlb_colored[j];
  EXPECT_GT(bound, 0.0);
  EXPECT_LT(bound, 0.01) << e.global[j];  // a fifth of a sample
  EXPECT_LT(std::abs(e.global[j] - truth), 3.0 * bound) << e.global[j] << " +- " << bound;
}

}  // namespace
}  // namespace aeroid
