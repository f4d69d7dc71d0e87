// The closed-form state Jacobian of the equations of motion
// (model/equations_of_motion_jacobian.cc) against its two independent
// references: the Jet autodiff of StateDerivativeWithJacobian (to 1e-12) and
// central differences of StateDerivative, on the shipped aircraft
// (workflows/aircraft: the F-16 DAVE-ML models with the F-14 table-5
// increment, stability axes and a low-Mach switch; the twin-jet's
// stability-axis DAVE-ML baseline and engine with its own increment; the
// HFB-320's null baseline, measured inclined thrust and fixed density with
// the textbook's linear increment), each with and without wind, a measured
// temperature, the atmosphere's density, an inclined thrust line and a
// moment reference away from the CG; the increment bound into the aircraft
// and evaluated by the filter's IncrementAtPoint; and the chain to the state
// over the flight columns the models write held to visiting every column,
// bit for bit.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/numeric_diff.h"
#include "estimation/increment_binding.h"
#include "estimation/increment_point.h"
#include "model/aircraft_config.h"
#include "model/equations_of_motion.h"
#include "model/model_structure.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

struct Variant {
  std::string name;
  bool wind = false, temperature = false, atmosphere_density = false, straight_thrust = false,
       reference_offset = false;
};
const Variant kVariants[] = {
    {"as configured"},
    {"wind", true},
    {"measured temperature", false, true},
    {"atmosphere density", false, false, true},
    {"straight thrust, reference offset", false, false, false, true, true},
    {"everything", true, true, true, true, true},
};

struct AircraftCase {
  Aircraft aircraft;  // with the increment bound
  IncrementModel model;
  std::vector<double> theta;
  StateVector x0;
};

// The aircraft with `structure` bound at random parameters (the increment
// then matters as much as the baseline) and the variant applied; in place,
// since the bound increment refers to s->model.
void MakeSetup(const std::string& aircraft, const std::string& structure, double speed,
               const Variant& v, std::mt19937* rng, AircraftCase* out) {
  AircraftCase& s = *out;
  s.model = LoadModelStructure(testing::SourcePath("workflows/structures/" + structure));
  s.x0.setZero();
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  s.theta = s.model.parameter_values();
  for (double& t : s.theta) t += 0.05 * unit(*rng);
  Aircraft base = LoadAircraftConfig(testing::SourcePath("workflows/aircraft/" + aircraft));
  if (v.wind) base.wind_ned = Eigen::Vector3d(7.0, -4.0, 1.5);
  if (v.temperature) base.temperature_input = base.AddInput("temperature", 262.0);
  if (v.atmosphere_density) base.fixed_density_kg_m3 = 0.0;
  if (v.straight_thrust) {
    base.engine.thrust_axis_body = Eigen::Vector3d::UnitX();
    base.engine.thrust_point_rel_cg_m = Eigen::Vector3d(-2.0, 0.3, 0.0);
    base.engine.model_reference_rel_cg_m = Eigen::Vector3d(-3.0, 0.0, 0.4);
  }
  if (v.reference_offset) base.geometry.aero_reference_rel_cg_m = Eigen::Vector3d(0.4, 0.05, -0.2);
  s.aircraft = WithIncrement(base, s.model, s.theta);
  s.aircraft.engine_scale = 0.9;
  s.x0[kStateU] = speed;
  s.x0[kStateW] = 0.08 * speed;
  s.x0[kStateTheta] = 0.05;
  s.x0[kStateDown] = -3000.0;
}

// A random state about x0 (rates, attitude, altitude, sideslip) and random
// controls about the defaults.
void RandomPoint(const AircraftCase& s, std::mt19937* rng, StateVector* x, InputVector* u) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  *x = s.x0;
  const double v = s.x0[kStateU];
  (*x)[kStateU] *= 1.0 + 0.4 * unit(*rng);
  (*x)[kStateV] = 0.1 * v * unit(*rng);
  (*x)[kStateW] += 0.15 * v * unit(*rng);
  for (int k = kStateP; k <= kStateR; ++k) (*x)[k] = 0.4 * unit(*rng);
  (*x)[kStatePhi] = 0.8 * unit(*rng);
  (*x)[kStateTheta] += 0.4 * unit(*rng);
  (*x)[kStatePsi] = 3.0 * unit(*rng);
  (*x)[kStateNorth] = 1000.0 * unit(*rng);
  (*x)[kStateEast] = 1000.0 * unit(*rng);
  (*x)[kStateDown] += 1500.0 * unit(*rng);
  *u = s.aircraft.DefaultInputs();
  for (int i = 0; i < u->size(); ++i) {
    const std::string& c = s.aircraft.inputs[i];
    if (c.rfind("delta_", 0) == 0) (*u)[i] = 0.1 * unit(*rng);
    if (c == "power_lever") (*u)[i] = 0.5 + 0.3 * unit(*rng);
    if (c == "thrust") (*u)[i] = 12000.0 * (1.0 + 0.3 * unit(*rng));
    if (c == "temperature") (*u)[i] = 262.0 + 10.0 * unit(*rng);
  }
}

struct Shipped {
  const char* aircraft;
  const char* structure;
  double speed;  // m/s
};
constexpr Shipped kShipped[] = {
    {"f16.toml", "f14_table5.toml", 160.0},  // M 0.3 switch inside the speed range
    {"twinjet.toml", "twinjet.toml", 110.0},
    {"hfb320.toml", "hfb320_linear_textbook_start.toml", 106.0},
};

bool HaveF16() { return std::ifstream(testing::SharedPath("data/daveml/F16_aero.dml")).good(); }

// Every column but the inputs' (documented as left zero), relative to the
// column's size.
void ExpectSameJacobian(const DynamicsJacobian& ref, const DynamicsJacobian& got,
                        const std::string& where) {
  ASSERT_EQ(ref.matrix.rows(), got.matrix.rows());
  ASSERT_EQ(ref.matrix.cols(), got.matrix.cols());
  EXPECT_TRUE(got.d_inputs().isZero()) << where;
  for (int c = 0; c < ref.matrix.cols(); ++c) {
    if (c >= kStateSize && c < kStateSize + ref.num_inputs) continue;
    const double scale = 1.0 + ref.matrix.col(c).cwiseAbs().maxCoeff();
    EXPECT_LT((ref.matrix.col(c) - got.matrix.col(c)).cwiseAbs().maxCoeff(), 1e-12 * scale)
        << where << ", column " << c;
  }
}

TEST(ClosedFormStateJacobian, EqualsTheJetJacobianOnTheShippedAircraftInEveryVariant) {
  std::mt19937 rng(11);
  int points = 0;
  for (const Shipped& sh : kShipped) {
    if (std::string(sh.aircraft) == "f16.toml" && !HaveF16()) continue;
    for (const Variant& v : kVariants) {
      AircraftCase s;
      MakeSetup(sh.aircraft, sh.structure, sh.speed, v, &rng, &s);
      IncrementAtPoint point(s.aircraft, s.model, s.theta);
      for (int trial = 0; trial < 25; ++trial, ++points) {
        StateVector x;
        InputVector u;
        RandomPoint(s, &rng, &x, &u);
        const std::string where =
            std::string(sh.aircraft) + ", " + v.name + ", trial " + std::to_string(trial);
        DynamicsJacobian jet, bound, hook;
        DynamicsOutputs o_jet, o_bound, o_hook;
        const StateVector a = StateDerivativeWithJacobian(s.aircraft, x, u, &jet, &o_jet);
        const StateVector b = StateDerivativeWithStateJacobian(s.aircraft, x, u, &bound, &o_bound);
        const StateVector c =
            StateDerivativeWithStateJacobian(s.aircraft, x, u, &hook, &o_hook, &point);
        const double tol = 1e-12 * (1.0 + a.cwiseAbs().maxCoeff());
        EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol) << where;
        EXPECT_LT((a - c).cwiseAbs().maxCoeff(), tol) << where;
        ExpectSameJacobian(jet, bound, where + " (bound increment)");
        ExpectSameJacobian(jet, hook, where + " (IncrementAtPoint)");
        for (const DynamicsOutputs* o : {&o_bound, &o_hook}) {
          EXPECT_LT((o->specific_force_body - o_jet.specific_force_body).norm(),
                    1e-12 * (1.0 + o_jet.specific_force_body.norm()))
              << where;
          EXPECT_LT((o->aero_coefficients_body - o_jet.aero_coefficients_body).norm(),
                    1e-12 * (1.0 + o_jet.aero_coefficients_body.norm()))
              << where;
          for (int k = 0; k < kFlightVariableCount; ++k)
            EXPECT_NEAR(o->flight_condition.value[k], o_jet.flight_condition.value[k],
                        1e-12 * (1.0 + std::abs(o_jet.flight_condition.value[k])))
                << where << ", flight variable " << k;
        }
        // The increment's parameter gradients come from the same point.
        const IncrementVariables vars =
            IncrementVariablesAt(s.aircraft, s.model, o_hook.flight_condition, u);
        IncrementEvaluation e = s.model.MakeEvaluation();
        s.model.Evaluate(vars, s.theta, &e);
        for (int j = 0; j < s.model.parameter_count(); ++j)
          EXPECT_EQ(point.evaluation().d_coefficient_d_parameter[j], e.d_coefficient_d_parameter[j])
              << where << ", parameter " << j;
      }
    }
  }
  EXPECT_GE(points, 2 * 6 * 25);
}

TEST(ClosedFormStateJacobian, MatchesCentralDifferencesOfTheStateDerivative) {
  std::mt19937 rng(3);
  for (const Shipped& sh : kShipped) {
    if (std::string(sh.aircraft) == "f16.toml" && !HaveF16()) continue;
    for (const Variant& v : {kVariants[0], kVariants[5]}) {
      AircraftCase s;
      MakeSetup(sh.aircraft, sh.structure, sh.speed, v, &rng, &s);
      for (int trial = 0; trial < 4; ++trial) {
        StateVector x;
        InputVector u;
        RandomPoint(s, &rng, &x, &u);
        DynamicsJacobian jac;
        StateDerivativeWithStateJacobian(s.aircraft, x, u, &jac);
        // [xdot; specific force] of the state.
        const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
            [&](const Eigen::VectorXd& xs) {
              DynamicsOutputs o;
              const StateVector xdot = StateDerivative(s.aircraft, StateVector(xs), u, &o);
              Eigen::VectorXd out(DynamicsJacobian::kRows);
              out << xdot, o.specific_force_body;
              return out;
            },
            x, 1e-7);
        const Eigen::MatrixXd analytic = jac.matrix.leftCols(kStateSize);
        EXPECT_LT(MaxRelativeError(analytic, numeric), 2e-6)
            << sh.aircraft << ", " << v.name << ", trial " << trial << "\n"
            << (analytic - numeric);
      }
    }
  }
}

// A zero baseline that does not say so (CoefficientModel::IsIdenticallyZero
// false): the equations evaluate it as any model.
class UnflaggedZeroModel final : public CoefficientModel {
 public:
  int num_inputs() const override { return 0; }
  int num_outputs() const override { return 6; }
  int InputIndex(const std::string&) const override { return -1; }
  int OutputIndex(const std::string& name) const override {
    static const char* kNames[6] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};
    for (int i = 0; i < 6; ++i)
      if (name == kNames[i]) return i;
    return -1;
  }
  std::vector<std::string> input_names() const override { return {}; }
  std::string source() const override { return "unflagged zero baseline"; }
  void Evaluate(const double*, double* out) const override { std::fill(out, out + 6, 0.0); }
  void EvaluateWithJacobian(const double*, double* out, double*) const override {
    std::fill(out, out + 6, 0.0);
  }
};

template <typename M>
bool SameBits(const M& a, const M& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(ClosedFormStateJacobian, SkipsTheNullBaselineWithTheBitsOfEvaluatingIt) {
  std::mt19937 rng(5);
  int points = 0;
  for (const Variant& v : {kVariants[0], kVariants[5]}) {
    AircraftCase s;
    MakeSetup("hfb320.toml", "hfb320_linear_textbook_start.toml", 106.0, v, &rng, &s);
    ASSERT_TRUE(s.aircraft.baseline.model->IsIdenticallyZero());
    Aircraft evaluated = s.aircraft;
    evaluated.baseline = BindModel(std::make_shared<UnflaggedZeroModel>(), {},
                                   {"CX", "CY", "CZ", "Cl", "Cm", "Cn"}, "test", &evaluated);
    ASSERT_FALSE(evaluated.baseline.model->IsIdenticallyZero());
    IncrementAtPoint skipped_point(s.aircraft, s.model, s.theta);
    IncrementAtPoint evaluated_point(evaluated, s.model, s.theta);
    for (int trial = 0; trial < 50; ++trial, ++points) {
      StateVector x;
      InputVector u;
      RandomPoint(s, &rng, &x, &u);
      const std::string where = v.name + ", trial " + std::to_string(trial);
      EXPECT_TRUE(SameBits(StateDerivative(s.aircraft, x, u), StateDerivative(evaluated, x, u)))
          << where;
      for (bool hook : {false, true}) {
        StateJacobian a, b;
        DynamicsOutputs oa, ob;
        const StateVector xa = StateDerivativeWithStateJacobian(
            s.aircraft, x, u, &a, &oa, hook ? &skipped_point : nullptr);
        const StateVector xb = StateDerivativeWithStateJacobian(
            evaluated, x, u, &b, &ob, hook ? &evaluated_point : nullptr);
        const std::string w = where + (hook ? " (IncrementAtPoint)" : " (bound increment)");
        EXPECT_TRUE(SameBits(xa, xb)) << w;
        EXPECT_TRUE(SameBits(a.d_state, b.d_state)) << w;
        EXPECT_TRUE(SameBits(a.d_specific_force, b.d_specific_force)) << w;
        EXPECT_TRUE(SameBits(a.d_engine_scale, b.d_engine_scale)) << w;
        EXPECT_TRUE(SameBits(a.d_increment, b.d_increment)) << w;
        EXPECT_TRUE(SameBits(oa.aero_coefficients_body, ob.aero_coefficients_body)) << w;
      }
    }
  }
  EXPECT_EQ(points, 100);
}

// The filter's IncrementAtPoint with the flight columns of PointIncrement's
// default (every one), or with those of `drop` taken out of its own: the
// references its flight-column mask is held to.
class MaskedPoint final : public PointIncrement {
 public:
  MaskedPoint(IncrementAtPoint* point, FlightColumns drop) : point_(point), drop_(drop) {}
  void Evaluate(const FlightCondition<double>& fc, const InputVector& u,
                Eigen::Matrix<double, 6, 1>* coefficients,
                Eigen::Matrix<double, 6, kFlightVariableCount>* d_flight) override {
    point_->Evaluate(fc, u, coefficients, d_flight);
  }
  FlightColumns flight_columns() const override {
    return drop_ == 0 ? kAllFlightColumns : point_->flight_columns() & ~drop_;
  }

 private:
  IncrementAtPoint* point_;
  FlightColumns drop_;
};

void ExpectSameStateJacobian(const StateJacobian& a, const StateJacobian& b,
                             const std::string& where) {
  EXPECT_TRUE(SameBits(a.d_state, b.d_state)) << where;
  EXPECT_TRUE(SameBits(a.d_specific_force, b.d_specific_force)) << where;
  EXPECT_TRUE(SameBits(a.d_engine_scale, b.d_engine_scale)) << where;
  EXPECT_TRUE(SameBits(a.d_increment, b.d_increment)) << where;
}

// The chain to the state visits only the flight columns the increment says
// it writes (IncrementAtPoint::flight_columns), and d fc / d x is formed on
// those rows only: every other column of its d_flight is +0, and the state
// Jacobian has every bit it has when every column is visited (and every row
// formed), on the shipped aircraft in every variant.
TEST(ClosedFormStateJacobian, VisitsTheIncrementsFlightColumnsWithTheBitsOfVisitingAll) {
  std::mt19937 rng(23);
  int points = 0;
  for (const Shipped& sh : kShipped) {
    if (std::string(sh.aircraft) == "f16.toml" && !HaveF16()) continue;
    for (const Variant& v : kVariants) {
      AircraftCase s;
      MakeSetup(sh.aircraft, sh.structure, sh.speed, v, &rng, &s);
      IncrementAtPoint point(s.aircraft, s.model, s.theta);
      MaskedPoint every_column(&point, 0);
      if (std::string(sh.aircraft) == "hfb320.toml") {
        EXPECT_NE(point.flight_columns(), kAllFlightColumns);  // alpha, V and q only
      }
      for (int trial = 0; trial < 12; ++trial, ++points) {
        StateVector x;
        InputVector u;
        RandomPoint(s, &rng, &x, &u);
        const std::string where =
            std::string(sh.aircraft) + ", " + v.name + ", trial " + std::to_string(trial);
        StateJacobian masked, all;
        DynamicsOutputs o_masked, o_all;
        const StateVector a =
            StateDerivativeWithStateJacobian(s.aircraft, x, u, &masked, &o_masked, &point);
        const StateVector b =
            StateDerivativeWithStateJacobian(s.aircraft, x, u, &all, &o_all, &every_column);
        EXPECT_TRUE(SameBits(a, b)) << where;
        ExpectSameStateJacobian(masked, all, where);
        Eigen::Matrix<double, 6, 1> c;
        Eigen::Matrix<double, 6, kFlightVariableCount> d;
        d.setConstant(std::numeric_limits<double>::quiet_NaN());
        point.Evaluate(o_masked.flight_condition, u, &c, &d);
        for (int j = 0; j < kFlightVariableCount; ++j) {
          if ((point.flight_columns() >> j) & 1) continue;
          for (int r = 0; r < 6; ++r)
            EXPECT_EQ(std::bit_cast<uint64_t>(d(r, j)), 0u) << where << ", flight variable " << j;
        }
      }
    }
  }
  EXPECT_GE(points, 2 * 6 * 12);
}

// The test above has teeth: a mask without one of the columns the HFB-320
// model's increment writes (alpha, airspeed, q) gives another Jacobian.
TEST(ClosedFormStateJacobian, ComesOutOtherWithoutAFlightColumnTheIncrementWrites) {
  std::mt19937 rng(29);
  AircraftCase s;
  MakeSetup("hfb320.toml", "hfb320_linear_textbook_start.toml", 106.0, kVariants[0], &rng, &s);
  IncrementAtPoint point(s.aircraft, s.model, s.theta);
  for (FlightVariable f : {FlightVariable::kAlpha, FlightVariable::kAirspeed, FlightVariable::kQ}) {
    ASSERT_TRUE(point.flight_columns() & FlightColumn(f));
    MaskedPoint wrong(&point, FlightColumn(f));
    StateVector x;
    InputVector u;
    RandomPoint(s, &rng, &x, &u);
    StateJacobian right_jac, wrong_jac;
    StateDerivativeWithStateJacobian(s.aircraft, x, u, &right_jac, nullptr, &point);
    StateDerivativeWithStateJacobian(s.aircraft, x, u, &wrong_jac, nullptr, &wrong);
    EXPECT_FALSE(SameBits(right_jac.d_state, wrong_jac.d_state)) << FlightVariableName(f);
  }
}

}  // namespace
}  // namespace aeroid
