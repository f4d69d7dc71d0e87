// Instrument biases shared by every maneuver (FilterColumns::
// global_output_biases, AeroProblemConfig::instrument_biases): their
// Jacobian columns against central differences, their agreement with the
// per-maneuver bias of the same channel, and their recovery from an archive
// whose alpha vane reads high.
#include <cmath>

#include <gtest/gtest.h>

#include "core/numeric_diff.h"
#include "estimation/aero_problem.h"
#include "estimation/aero_test_case.h"
#include "estimation/simple_filter.h"
#include "estimation/tau_schedule.h"
#include "model/aircraft_config.h"

namespace aeroid {
namespace {

struct Case {
  Aircraft aircraft = testing_aero::Baseline();
  IncrementModel model = testing_aero::StructureWithZeros();
  FilterData data;
  FilterColumns columns;
  Case() {
    const std::vector<Maneuver> ms =
        testing_aero::SyntheticArchive(1, 4.0);
    AeroProblemConfig config;
    data = MakeFilterData(ms[0], aircraft, config, ChannelWeights(ms, config, {}));
    data.sensors.alpha_vane = Eigen::Vector3d(4.0, 0.0, -0.3);
    data.sensors.accelerometer = Eigen::Vector3d(0.3, 0.05, 0.1);
    data.sensors.air_data_delay_s = {0.03, 0.04, 0.02};
    columns.increment_parameters = model.FreeParameters();
    columns.engine_scale = true;
    columns.global_output_biases = {AeroOutput::kAlpha, AeroOutput::kTheta, AeroOutput::kAz,
                                    AeroOutput::kQ, AeroOutput::kAirspeed};
    columns.initial_states = {kStateU, kStateW};
    columns.output_biases = {AeroOutput::kBeta};
  }
  int num_increment() const { return static_cast<int>(columns.increment_parameters.size()); }
  // Residuals (and Jacobians) at a stacked vector [increment; K_e; global
  // biases; locals].
  bool Run(const FilterSettings& settings, const Eigen::VectorXd& z, bool jac,
           ManeuverResiduals* r) const {
    const int ni = num_increment(), nb = static_cast<int>(columns.global_output_biases.size());
    std::vector<double> theta(z.data(), z.data() + ni);
    FilterValues v{theta, z[ni], z.tail(columns.num_local()),
                   std::span<const double>(z.data() + ni + 1, static_cast<size_t>(nb))};
    return RunSimpleFilter(aircraft, model, data, settings, columns, v, jac, r);
  }
};

Eigen::VectorXd TestPoint(const Case& c) {
  Eigen::VectorXd z(c.columns.num_global() + c.columns.num_local());
  z << 0.02, 0.04, 0.01, 0.004, 0.005, -0.1, -2.0, -0.05, 0.02, 0.9,  // increment, K_e
      0.002, -0.001, 0.05, 0.0005, 0.3,                               // instrument biases
      0.3, -0.2,                                                      // initial u, w
      0.001;                                                          // beta bias
  return z;
}

TEST(InstrumentBiases, JacobianColumnsMatchCentralDifferences) {
  const Case c;
  ASSERT_EQ(c.model.parameter_count(), c.num_increment());
  for (FilterPrediction p : {FilterPrediction::kEuler, FilterPrediction::kRk4}) {
    FilterSettings s = FilterSettings::Uniform(0.7);
    s.prediction = p;
    const Eigen::VectorXd z = TestPoint(c);
    ManeuverResiduals r;
    ASSERT_TRUE(c.Run(s, z, true, &r));
    Eigen::MatrixXd analytic(r.residuals.size(), z.size());
    analytic << r.jac_global, r.jac_local;
    const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
        [&](const Eigen::VectorXd& x) {
          ManeuverResiduals rx;
          EXPECT_TRUE(c.Run(s, x, false, &rx));
          return Eigen::VectorXd(rx.residuals);
        },
        z);
    EXPECT_LT(MaxRelativeError(analytic, numeric), 2e-5);
    // The bias columns have teeth: each moves the residuals.
    for (int b = 0; b < 5; ++b)
      EXPECT_GT(analytic.col(c.columns.first_global_bias() + b).cwiseAbs().maxCoeff(), 1.0);
  }
}

TEST(InstrumentBiases, AGlobalBiasActsAsTheSameBiasOfEachManeuver) {
  // One maneuver: the archive's alpha bias and the maneuver's alpha bias are
  // the same parameter, so residuals and Jacobian columns agree.
  Case global, local;
  global.columns.global_output_biases = {AeroOutput::kAlpha};
  global.columns.output_biases = {};
  local.columns.global_output_biases = {};
  local.columns.output_biases = {AeroOutput::kAlpha};
  const FilterSettings s = FilterSettings::Uniform(0.5);
  const int ni = global.num_increment();
  const Eigen::VectorXd start = TestPoint(Case()).head(ni + 1);  // increment, K_e
  Eigen::VectorXd zg(ni + 2 + 2), zl(ni + 1 + 3);
  zg << start, 0.003, 0.3, -0.2;
  zl << start, 0.3, -0.2, 0.003;
  ManeuverResiduals rg, rl;
  ASSERT_TRUE(global.Run(s, zg, true, &rg));
  ASSERT_TRUE(local.Run(s, zl, true, &rl));
  EXPECT_LT((rg.residuals - rl.residuals).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((rg.jac_global.col(ni + 1) - rl.jac_local.col(2)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT(rg.jac_global.col(ni + 1).cwiseAbs().maxCoeff(), 1.0);
}

struct BiasedArchiveFit {
  TauScheduleResult result;
  MultiManeuverEstimate estimate;
  std::vector<std::string> names;
};

// Six maneuvers (12 s) whose alpha vane reads `bias` high (the generator's
// [bias] alpha), estimated with `config`.
BiasedArchiveFit FitBiasedArchive(double bias, const AeroProblemConfig& config) {
  std::vector<Maneuver> ms =
      testing_aero::SyntheticArchive(testing_aero::TruthModel(), 6, 12.0, [&](toml::table* c) {
        testing::SetConfig(c, "bias", "alpha", toml::value<double>(bias));
      });
  std::vector<FilterData> data;
  const std::map<std::string, double> w = ChannelWeights(ms, config, {});
  const Aircraft aircraft = testing_aero::Baseline();
  for (const Maneuver& m : ms) data.push_back(MakeFilterData(m, aircraft, config, w));
  AeroProblem problem(aircraft, testing_aero::StructureWithZeros(), std::move(data), config);
  BiasedArchiveFit fit;
  fit.names = problem.GlobalNames();
  fit.estimate = problem.InitialEstimate();
  TauScheduleOptions schedule;
  schedule.taus_s = {0.05, 0.5, 2.0};
  fit.result = RunTauSchedule(&problem, schedule, &fit.estimate);
  return fit;
}

TEST(InstrumentBiases, RecoversAnAlphaVaneBiasTheCalibrationLeft) {
  // The twin-jet archive's vane bias (0.3 deg); in light turbulence the
  // data bound it to about 0.05 deg.
  const double bias = 0.3 * M_PI / 180.0;
  AeroProblemConfig with;
  with.instrument_biases = {"alpha"};
  const BiasedArchiveFit freed = FitBiasedArchive(bias, with);
  ASSERT_TRUE(freed.result.converged) << freed.result.message;
  ASSERT_EQ(freed.names.back(), "bias.alpha");
  const int j = static_cast<int>(freed.names.size()) - 1;
  const double bound = freed.result.statistics.crlb_colored[j];
  EXPECT_GT(bound, 0.0);
  EXPECT_LT(bound, 0.5 * bias);  // the data identify it
  EXPECT_LT(std::abs(freed.estimate.global[j] - bias), 3.0 * bound)
      << freed.estimate.global[j] << " +- " << bound;
  // Held at zero, the bias misfits the data: the final case's cost is higher.
  const BiasedArchiveFit held = FitBiasedArchive(bias, AeroProblemConfig());
  EXPECT_GT(held.result.cases.back().lm.final_cost,
            1.005 * freed.result.cases.back().lm.final_cost);
}

}  // namespace
}  // namespace aeroid
