// Exact derivatives of the F-16 models (forward-mode through the compiled
// plan) against central differences at many random points away from the
// breakpoints, the documented one-sided behaviour at kinks, SI boundary
// units, and thread safety.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "core/numeric_diff.h"
#include "core/units.h"
#include "model/daveml_coefficient_model.h"
#include "model/daveml_model.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::VectorXd Outputs(const DaveMlModel& m, const Eigen::VectorXd& in) {
  Eigen::VectorXd out(m.num_outputs());
  m.Evaluate(in.data(), out.data());
  return out;
}

Eigen::MatrixXd Jacobian(const DaveMlModel& m, const Eigen::VectorXd& in) {
  Eigen::VectorXd out(m.num_outputs());
  RowMajor jac(m.num_outputs(), m.num_inputs());
  m.EvaluateWithJacobian(in.data(), out.data(), jac.data());
  EXPECT_EQ((out - Outputs(m, in)).norm(), 0.0);
  return jac;
}

// Distance (deg) from x_deg to the nearest of the breakpoints.
double ClearanceDeg(double x_deg, const std::vector<double>& bps) {
  double d = 1e9;
  for (double b : bps) d = std::min(d, std::abs(x_deg - b));
  return d;
}

TEST(DaveMlJacobian, MatchesCentralDifferencesForTheF16AeroModel) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/daveml/F16_aero.dml");
  DaveMlModel aero = LoadDaveMl(path);
  ASSERT_EQ(aero.num_inputs(), 9);
  const int vt = aero.InputIndex("trueAirspeed"), alpha = aero.InputIndex("alpha"),
            beta = aero.InputIndex("angleOfSideslip"), el = aero.InputIndex("elevatorDeflection");
  const std::vector<double> alpha_bp = {-10, -5, 0, 5, 10, 15, 20, 25, 30, 35, 40, 45};
  const std::vector<double> beta_bp = {-30, -25, -20, -15, -10, -5, 0, 5, 10, 15, 20, 25, 30};
  const std::vector<double> el_bp = {-24, -12, 0, 12, 24};
  std::mt19937 rng(2024);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  int checked = 0;
  double worst = 0.0;
  while (checked < 200) {
    Eigen::VectorXd in(9);
    for (int i = 0; i < 9; ++i) in[i] = uniform(-0.5, 0.5);  // rates in rad/s, controls below
    in[vt] = uniform(60.0, 250.0);
    in[alpha] = uniform(-10.0, 45.0) * kDegToRad;
    in[beta] = uniform(-30.0, 30.0) * kDegToRad;
    in[el] = uniform(-24.0, 24.0) * kDegToRad;
    in[aero.InputIndex("aileronDeflection")] = uniform(-21.5, 21.5) * kDegToRad;
    in[aero.InputIndex("rudderDeflection")] = uniform(-30.0, 30.0) * kDegToRad;
    if (ClearanceDeg(in[alpha] / kDegToRad, alpha_bp) < 0.01 ||
        ClearanceDeg(in[beta] / kDegToRad, beta_bp) < 0.01 ||
        ClearanceDeg(in[el] / kDegToRad, el_bp) < 0.01)
      continue;
    Eigen::MatrixXd numeric =
        CentralDifferenceJacobian([&](const Eigen::VectorXd& x) { return Outputs(aero, x); }, in);
    const double e = MaxRelativeError(Jacobian(aero, in), numeric);
    worst = std::max(worst, e);
    EXPECT_LT(e, 1e-7) << "point " << checked << ": " << in.transpose();
    ++checked;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(DaveMlJacobian, MatchesCentralDifferencesForTheF16PropulsionModel) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/daveml/F16_prop.dml");
  DaveMlModel prop = LoadDaveMl(path);
  const int pwr = prop.InputIndex("powerLeverAngle"), alt = prop.InputIndex("altitudeMSL"),
            mach = prop.InputIndex("mach");
  ASSERT_EQ(prop.input_unit_si(pwr), "1");  // percent given as a fraction
  ASSERT_EQ(prop.input_unit_si(alt), "m");
  std::mt19937 rng(11);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  for (int checked = 0; checked < 200;) {
    Eigen::VectorXd in(3);
    in[pwr] = uniform(0.0, 1.0);
    in[alt] = uniform(0.0, 50000.0) * kFtToM;
    in[mach] = uniform(0.0, 1.0);
    const double alt_ft = in[alt] / kFtToM;
    if (std::abs(in[pwr] - 0.5) < 1e-3 || std::abs(std::remainder(alt_ft, 10000.0)) < 10.0 ||
        std::abs(std::remainder(in[mach], 0.2)) < 1e-3)
      continue;
    // Thrust is in N (~1e4): a step of 1e-4 keeps rounding small, and central
    // differences of the piecewise (bi)linear thrust are exact within a cell.
    Eigen::MatrixXd numeric = CentralDifferenceJacobian(
        [&](const Eigen::VectorXd& x) { return Outputs(prop, x); }, in, 1e-4);
    EXPECT_LT(MaxRelativeError(Jacobian(prop, in), numeric), 1e-7) << in.transpose() << "\n"
                                                                   << Jacobian(prop, in) << "\n"
                                                                   << numeric;
    ++checked;
  }
}

TEST(DaveMlJacobian, IsOneSidedAtBreakpointsAndZeroWhereInputsAreHeld) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/daveml/F16_aero.dml");
  DaveMlModel aero = LoadDaveMl(path);
  const int alpha = aero.InputIndex("angleOfAttack"), vt = aero.InputIndex("vt"),
            q = aero.InputIndex("bodyAngularRate_Pitch");
  const int cx = aero.OutputIndex("aeroBodyForceCoefficient_X"), cm = aero.OutputIndex("cm");
  Eigen::VectorXd in = Eigen::VectorXd::Zero(9);
  in[vt] = 150.0;
  in[q] = 0.2;
  in[aero.InputIndex("el")] = 3.0 * kDegToRad;
  in[aero.InputIndex("beta")] = 4.0 * kDegToRad;
  // Exactly on the 10 deg breakpoint: the derivative of the interval above.
  in[alpha] = 10.0 * kDegToRad;
  const Eigen::MatrixXd jac = Jacobian(aero, in);
  const double h = 1e-7;
  Eigen::VectorXd up = in, down = in;
  up[alpha] += h;
  down[alpha] -= h;
  const Eigen::VectorXd right = (Outputs(aero, up) - Outputs(aero, in)) / h;
  const Eigen::VectorXd left = (Outputs(aero, in) - Outputs(aero, down)) / h;
  EXPECT_NEAR(jac(cm, alpha), right[cm], 1e-6 * std::abs(right[cm]));
  EXPECT_GT(std::abs(right[cm] - left[cm]), 1e-3);  // it is a real kink
  // Beyond the tables' alpha range (45 deg) the tables hold: no alpha slope.
  in[alpha] = 50.0 * kDegToRad;
  EXPECT_EQ(Jacobian(aero, in)(cx, alpha), 0.0);
  // Below trueAirspeed's minValue (0.1 ft/s) the speed is held: no vt slope.
  in[alpha] = 7.0 * kDegToRad;
  in[vt] = 0.01;
  EXPECT_EQ(Jacobian(aero, in)(cx, vt), 0.0);
  EXPECT_NE(Jacobian(aero, in)(cx, q), 0.0);
}

TEST(DaveMlModel, ConvertsAtTheBoundaryAndBindsByNameOrVarId) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/daveml/F16_aero.dml");
  DaveMlModel aero = LoadDaveMl(path);
  EXPECT_EQ(aero.InputIndex("angleOfAttack"), aero.InputIndex("alpha"));
  EXPECT_EQ(aero.InputIndex("nonsense"), -1);
  EXPECT_EQ(aero.input_unit_si(aero.InputIndex("alpha")), "rad");
  EXPECT_EQ(aero.input_unit_si(aero.InputIndex("vt")), "m/s");
  const int cbar = aero.OutputIndex("referenceWingChord"), sref = aero.OutputIndex("sref");
  std::vector<double> in(9, 0.0), out(aero.num_outputs());
  in[aero.InputIndex("vt")] = 100.0;
  aero.Evaluate(in.data(), out.data());
  EXPECT_DOUBLE_EQ(out[cbar], 11.32 * kFtToM);
  EXPECT_DOUBLE_EQ(out[sref], 300.0 * kFtToM * kFtToM);
  // One breakpoint search per (breakpoint set, input): alpha, el, |beta|, beta.
  EXPECT_EQ(aero.plan().searches.size(), 4u);
}

// The directional Jacobian (forward mode on the wanted inputs' lanes alone)
// against the full one's columns, bit for bit, and the CoefficientModel
// default (the full Jacobian, then the columns) the same: on the F-16 aero
// and engine models and the twin-jet's, with every kind of subset.
TEST(DaveMlJacobian, OfSomeInputsIsTheFullJacobiansColumnsBitForBit) {
  AEROID_REQUIRE_SHARED_FILE(aero_path, "data/daveml/F16_aero.dml");
  AEROID_REQUIRE_SHARED_FILE(prop_path, "data/daveml/F16_prop.dml");
  const std::string twinjet = testing::SourcePath("workflows/aircraft/twinjet_aero.dml");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.6);
  int compared = 0;
  for (const std::string& path : {aero_path, prop_path, twinjet}) {
    const DaveMlModel m = LoadDaveMl(path);
    const DaveMlCoefficientModel as_coefficients(m);
    const int ni = m.num_inputs(), no = m.num_outputs();
    for (int point = 0; point < 50; ++point) {
      std::vector<double> in(ni), out(no), full(static_cast<size_t>(no) * ni);
      for (double& x : in) x = u(rng);
      for (int i = 0; i < ni; ++i)  // airspeeds and altitudes where the tables are
        if (m.input_unit_si(i) == "m/s") in[i] = 150.0;
        else if (m.input_unit_si(i) == "m") in[i] = 3000.0;
      m.EvaluateWithJacobian(in.data(), out.data(), full.data());
      // A random subset in ascending order, and one in reverse.
      std::vector<int> wanted;
      for (int i = 0; i < ni; ++i)
        if (rng() % 2) wanted.push_back(i);
      for (const bool reversed : {false, true}) {
        if (reversed) std::reverse(wanted.begin(), wanted.end());
        const int nw = static_cast<int>(wanted.size());
        std::vector<double> out2(no), part(static_cast<size_t>(no) * nw),
            part2(static_cast<size_t>(no) * nw), out3(no);
        m.EvaluateWithJacobianOf(in.data(), out2.data(), wanted.data(), nw, part.data());
        as_coefficients.CoefficientModel::EvaluateWithJacobianOf(in.data(), out3.data(),
                                                                 wanted.data(), nw, part2.data());
        ASSERT_EQ(out2, out) << path;
        ASSERT_EQ(out3, out) << path;
        for (int o = 0; o < no; ++o)
          for (int q = 0; q < nw; ++q) {
            const double f = full[static_cast<size_t>(o) * ni + wanted[q]];
            ASSERT_EQ(std::memcmp(&part[static_cast<size_t>(o) * nw + q], &f, sizeof f), 0)
                << path << " output " << o << " input " << wanted[q];
            ASSERT_EQ(std::memcmp(&part2[static_cast<size_t>(o) * nw + q], &f, sizeof f), 0);
            ++compared;
          }
      }
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST(DaveMlModel, GivesTheSameNumbersFromManyThreadsAtOnce) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/daveml/F16_aero.dml");
  const DaveMlModel aero = LoadDaveMl(path);
  auto run = [&](int seed, std::vector<double>* sums) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.3, 0.6);
    std::vector<double> in(9), out(aero.num_outputs()), jac(9 * aero.num_outputs());
    for (int k = 0; k < 2000; ++k) {
      for (double& x : in) x = u(rng);
      in[aero.InputIndex("vt")] = 150.0;
      aero.EvaluateWithJacobian(in.data(), out.data(), jac.data());
      for (double v : jac) sums->push_back(v);
    }
  };
  std::vector<double> serial, a, b;
  run(1, &serial);
  std::thread t1(run, 1, &a), t2(run, 1, &b);
  t1.join();
  t2.join();
  EXPECT_EQ(serial, a);
  EXPECT_EQ(serial, b);
}

}  // namespace
}  // namespace aeroid
