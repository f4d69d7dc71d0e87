// Table lookups against independent references: exhaustive definitions of the
// discrete interpolations, a dense-system natural cubic spline, the bilinear
// formula, and the clamping/extrapolation rules of independentVarRef.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "model/daveml_model.h"
#include "model/daveml_units.h"

namespace aeroid {
namespace {

const std::vector<double> kBp = {1.0, 3.0, 4.0, 6.0, 7.5};
const std::vector<double> kY = {2.0, -1.0, 0.5, 3.0, 1.0};

std::string List(const std::vector<double>& v) {
  std::string s;
  char buffer[32];
  for (double x : v) {
    std::snprintf(buffer, sizeof buffer, "%.17g, ", x);
    s += buffer;
  }
  return s;
}

// One input x, output f(x) = table over kBp with the given attributes.
std::string OneDimensional(const std::string& attributes) {
  return "<DAVEfunc>\n<variableDef name=\"x\" varID=\"x\" units=\"nd\"><isInput/></variableDef>\n"
         "<variableDef name=\"f\" varID=\"f\" units=\"nd\"><isOutput/></variableDef>\n"
         "<breakpointDef bpID=\"B\"><bpVals>" +
         List(kBp) +
         "</bpVals></breakpointDef>\n"
         "<function name=\"F\"><independentVarRef varID=\"x\" " +
         attributes +
         "/>\n"
         "<dependentVarRef varID=\"f\"/><functionDefn><griddedTableDef gtID=\"T\">"
         "<breakpointRefs><bpRef bpID=\"B\"/></breakpointRefs><dataTable>" +
         List(kY) + "</dataTable></griddedTableDef></functionDefn></function>\n</DAVEfunc>\n";
}

double Eval(const DaveMlModel& m, double x, double* dfdx = nullptr) {
  double f = 0.0, j = 0.0;
  m.EvaluateWithJacobian(&x, &f, &j);
  if (dfdx) *dfdx = j;
  double plain = 0.0;
  m.Evaluate(&x, &plain);
  EXPECT_EQ(plain, f);
  return f;
}

TEST(DaveMlTables, DiscreteFloorAndCeilingMatchTheirExhaustiveDefinitions) {
  DaveMlModel discrete = ParseDaveMl(OneDimensional("interpolate=\"discrete\""), "d.dml");
  DaveMlModel floor = ParseDaveMl(OneDimensional("interpolate=\"floor\""), "f.dml");
  DaveMlModel ceiling = ParseDaveMl(OneDimensional("interpolate=\"ceiling\""), "c.dml");
  for (double x = 0.0; x <= 8.5; x += 0.125) {
    // Exhaustive references over the breakpoints (ends held).
    size_t nearest = 0, below = 0, above = kBp.size() - 1;
    for (size_t i = 0; i < kBp.size(); ++i) {
      const double d = std::abs(x - kBp[i]), best = std::abs(x - kBp[nearest]);
      if (d < best || (d == best && kBp[i] > kBp[nearest])) nearest = i;  // midpoint rounds up
      if (kBp[i] <= x) below = i;
    }
    for (size_t i = kBp.size(); i-- > 0;)
      if (kBp[i] >= x) above = i;
    double slope = 1.0;
    EXPECT_EQ(Eval(discrete, x, &slope), kY[nearest]) << x;
    EXPECT_EQ(slope, 0.0);
    EXPECT_EQ(Eval(floor, x), kY[below]) << x;
    EXPECT_EQ(Eval(ceiling, x), kY[above]) << x;
  }
}

TEST(DaveMlTables, LinearHoldsOrExtrapolatesAsItsAttributesSay) {
  DaveMlModel neither = ParseDaveMl(OneDimensional(""), "n.dml");
  DaveMlModel both = ParseDaveMl(OneDimensional("extrapolate=\"both\""), "b.dml");
  DaveMlModel limited =
      ParseDaveMl(OneDimensional("min=\"2\" max=\"9\" extrapolate=\"max\""), "l.dml");
  double slope = 0.0;
  EXPECT_DOUBLE_EQ(Eval(neither, 3.5, &slope), -0.25);
  EXPECT_DOUBLE_EQ(slope, 1.5);
  EXPECT_DOUBLE_EQ(Eval(neither, 0.0, &slope), 2.0);
  EXPECT_EQ(slope, 0.0);
  EXPECT_DOUBLE_EQ(Eval(neither, 9.0, &slope), 1.0);
  EXPECT_EQ(slope, 0.0);
  EXPECT_DOUBLE_EQ(Eval(both, 0.0, &slope), 3.5);  // slope -1.5 continued below
  EXPECT_DOUBLE_EQ(slope, -1.5);
  EXPECT_DOUBLE_EQ(Eval(both, 9.0, &slope), -1.0);  // slope -4/3 continued above
  EXPECT_DOUBLE_EQ(slope, -2.0 / 1.5);
  EXPECT_DOUBLE_EQ(Eval(limited, 0.0, &slope), 0.5);  // held at min = 2
  EXPECT_EQ(slope, 0.0);
  EXPECT_DOUBLE_EQ(Eval(limited, 8.5, &slope), 1.0 - 2.0 / 1.5);
  EXPECT_DOUBLE_EQ(Eval(limited, 12.0, &slope), 1.0 - 3.0 / 1.5);  // held at max = 9
  EXPECT_EQ(slope, 0.0);
  // At an interior breakpoint the derivative is the right-hand one.
  EXPECT_DOUBLE_EQ(Eval(neither, 3.0, &slope), -1.0);
  EXPECT_DOUBLE_EQ(slope, 1.5);
  EXPECT_DOUBLE_EQ(Eval(neither, 7.5, &slope), 1.0);  // last breakpoint: the inside one
  EXPECT_DOUBLE_EQ(slope, -2.0 / 1.5);
}

// Natural cubic spline from the full system of 4 coefficients per interval.
double DenseNaturalSpline(double x, double* slope) {
  const int n = static_cast<int>(kBp.size()) - 1, unknowns = 4 * n;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(unknowns, unknowns);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(unknowns);
  int row = 0;
  auto poly = [&](int i, double u, int derivative, double sign) {  // p_i(u), u = x - x_i
    const double terms[3][4] = {
        {1, u, u * u, u * u * u}, {0, 1, 2 * u, 3 * u * u}, {0, 0, 2, 6 * u}};
    for (int k = 0; k < 4; ++k) a(row, 4 * i + k) += sign * terms[derivative][k];
  };
  for (int i = 0; i < n; ++i) {
    const double h = kBp[i + 1] - kBp[i];
    poly(i, 0, 0, 1), b[row++] = kY[i];
    poly(i, h, 0, 1), b[row++] = kY[i + 1];
    if (i + 1 < n) {
      poly(i, h, 1, 1), poly(i + 1, 0, 1, -1), ++row;
      poly(i, h, 2, 1), poly(i + 1, 0, 2, -1), ++row;
    }
  }
  poly(0, 0, 2, 1), ++row;
  poly(n - 1, kBp[n] - kBp[n - 1], 2, 1), ++row;
  Eigen::VectorXd c = a.fullPivLu().solve(b);
  int i = 0;
  while (i + 1 < n && x >= kBp[i + 1]) ++i;
  const double u = x - kBp[i];
  *slope = c[4 * i + 1] + 2 * c[4 * i + 2] * u + 3 * c[4 * i + 3] * u * u;
  return c[4 * i] + c[4 * i + 1] * u + c[4 * i + 2] * u * u + c[4 * i + 3] * u * u * u;
}

TEST(DaveMlTables, CubicSplineMatchesADenseNaturalSplineSolve) {
  DaveMlModel spline = ParseDaveMl(OneDimensional("interpolate=\"cubicSpline\""), "s.dml");
  for (double x = 1.0; x <= 7.5; x += 0.0625) {
    double slope = 0.0, ref_slope = 0.0;
    const double ref = DenseNaturalSpline(x, &ref_slope);
    EXPECT_NEAR(Eval(spline, x, &slope), ref, 1e-12) << x;
    EXPECT_NEAR(slope, ref_slope, 1e-11) << x;
  }
  // Beyond the ends with extrapolation: continued with the end slope.
  DaveMlModel extrapolated =
      ParseDaveMl(OneDimensional("interpolate=\"cubicSpline\" extrapolate=\"both\""), "e.dml");
  double end_slope = 0.0, slope = 0.0;
  DenseNaturalSpline(7.5, &end_slope);
  EXPECT_NEAR(Eval(extrapolated, 8.5, &slope), 1.0 + end_slope, 1e-12);
  EXPECT_NEAR(slope, end_slope, 1e-12);
}

TEST(DaveMlTables, TwoDimensionalTablesAreBilinearAndShareTheirSearches) {
  // f(x, y) and g(x, y) over the same breakpoints: one search per input in total.
  const std::vector<double> xs = {0, 1, 3}, ys = {-2, 0, 2, 5};
  std::vector<double> f(12), g(12);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 12; ++i) f[i] = u(rng), g[i] = u(rng);
  auto function = [&](const std::string& out, const std::vector<double>& data) {
    return "<variableDef name=\"" + out + "\" varID=\"" + out +
           "\" units=\"nd\"><isOutput/></variableDef>\n"
           "<function name=\"" +
           out +
           "\"><independentVarRef varID=\"x\"/><independentVarRef varID=\"y\"/>"
           "<dependentVarRef varID=\"" +
           out + "\"/><functionDefn><griddedTableDef gtID=\"" + out +
           "T\">"
           "<breakpointRefs><bpRef bpID=\"X\"/><bpRef bpID=\"Y\"/></breakpointRefs><dataTable>" +
           List(data) + "</dataTable></griddedTableDef></functionDefn></function>\n";
  };
  std::string text =
      "<DAVEfunc>\n<variableDef name=\"x\" varID=\"x\" units=\"nd\"><isInput/></variableDef>\n"
      "<variableDef name=\"y\" varID=\"y\" units=\"nd\"><isInput/></variableDef>\n"
      "<breakpointDef bpID=\"X\"><bpVals>" +
      List(xs) +
      "</bpVals></breakpointDef>\n"
      "<breakpointDef bpID=\"Y\"><bpVals>" +
      List(ys) + "</bpVals></breakpointDef>\n" + function("f", f) + function("g", g) +
      "</DAVEfunc>\n";
  DaveMlModel model = ParseDaveMl(text, "2d.dml");
  EXPECT_EQ(model.plan().searches.size(), 2u);
  EXPECT_EQ(model.plan().tables.size(), 2u);
  for (int trial = 0; trial < 50; ++trial) {
    const double in[2] = {std::uniform_real_distribution<double>(0, 3)(rng),
                          std::uniform_real_distribution<double>(-2, 5)(rng)};
    int i = in[0] < 1 ? 0 : 1, j = in[1] < 0 ? 0 : in[1] < 2 ? 1 : 2;
    const double tx = (in[0] - xs[i]) / (xs[i + 1] - xs[i]),
                 ty = (in[1] - ys[j]) / (ys[j + 1] - ys[j]);
    auto at = [&](int a, int b) { return f[(i + a) * 4 + (j + b)]; };
    const double ref = (1 - tx) * (1 - ty) * at(0, 0) + (1 - tx) * ty * at(0, 1) +
                       tx * (1 - ty) * at(1, 0) + tx * ty * at(1, 1);
    double out[2];
    model.Evaluate(in, out);
    EXPECT_NEAR(out[0], ref, 1e-14);
  }
}

TEST(DaveMlTables, ReadsUngriddedAndInlinePointFunctions) {
  const std::string text =
      "<DAVEfunc>\n<variableDef name=\"x\" varID=\"x\" units=\"nd\"><isInput/></variableDef>\n"
      "<variableDef name=\"u\" varID=\"u\" units=\"nd\"><isOutput/></variableDef>\n"
      "<variableDef name=\"p\" varID=\"p\" units=\"nd\"><isOutput/></variableDef>\n"
      "<function name=\"U\"><independentVarRef varID=\"x\"/><dependentVarRef varID=\"u\"/>"
      "<functionDefn><ungriddedTableDef utID=\"UT\"><dataPoint>2 20</dataPoint>"
      "<dataPoint>0 0</dataPoint><dataPoint>1 "
      "5</dataPoint></ungriddedTableDef></functionDefn></function>\n"
      "<function name=\"P\"><independentVarPts varID=\"x\" extrapolate=\"both\">0 "
      "4</independentVarPts>"
      "<dependentVarPts varID=\"p\">1 9</dependentVarPts></function>\n</DAVEfunc>\n";
  DaveMlModel model = ParseDaveMl(text, "points.dml");
  const double in = 1.5;
  double out[2];
  model.Evaluate(&in, out);
  EXPECT_DOUBLE_EQ(out[0], 12.5);
  EXPECT_DOUBLE_EQ(out[1], 4.0);
}

TEST(DaveMlTables, TreatASingleBreakpointDimensionAsConstant) {
  const std::string text =
      "<DAVEfunc>\n<variableDef varID=\"x\" units=\"nd\"><isInput/></variableDef>\n"
      "<variableDef varID=\"y\" units=\"nd\"><isInput/></variableDef>\n"
      "<variableDef varID=\"f\" units=\"nd\"><isOutput/></variableDef>\n"
      "<breakpointDef bpID=\"ONE\"><bpVals>5</bpVals></breakpointDef>\n"
      "<breakpointDef bpID=\"B\"><bpVals>0 2</bpVals></breakpointDef>\n"
      "<function name=\"F\"><independentVarRef varID=\"x\"/><independentVarRef varID=\"y\"/>"
      "<dependentVarRef varID=\"f\"/><functionDefn><griddedTableDef gtID=\"T\"><breakpointRefs>"
      "<bpRef bpID=\"ONE\"/><bpRef bpID=\"B\"/></breakpointRefs><dataTable>1 3</dataTable>"
      "</griddedTableDef></functionDefn></function>\n</DAVEfunc>\n";
  DaveMlModel model = ParseDaveMl(text, "single.dml");
  for (double x : {-4.0, 5.0, 12.0}) {
    const double in[2] = {x, 0.5};
    double f = 0.0, jac[2] = {};
    model.EvaluateWithJacobian(in, &f, jac);
    EXPECT_DOUBLE_EQ(f, 1.5);
    EXPECT_EQ(jac[0], 0.0);
    EXPECT_DOUBLE_EQ(jac[1], 1.0);
  }
}

TEST(DaveMlTables, RefuseCubicSplinesOnMoreThanOneDimension) {
  std::string text =
      "<DAVEfunc>\n<variableDef varID=\"x\" units=\"nd\"><isInput/></variableDef>\n"
      "<variableDef varID=\"f\" units=\"nd\"/>\n<breakpointDef bpID=\"B\"><bpVals>0 "
      "1</bpVals></breakpointDef>\n"
      "<function name=\"F\">\n<independentVarRef varID=\"x\" interpolate=\"cubicSpline\"/>"
      "<independentVarRef varID=\"x\"/><dependentVarRef "
      "varID=\"f\"/><functionDefn><griddedTableDef gtID=\"T\">"
      "<breakpointRefs><bpRef bpID=\"B\"/><bpRef bpID=\"B\"/></breakpointRefs><dataTable>1 2 3 4"
      "</dataTable></griddedTableDef></functionDefn></function>\n</DAVEfunc>\n";
  try {
    ParseDaveMl(text, "cubic2d.dml");
    FAIL() << "accepted a 2-D cubic spline";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cubic2d.dml:6 <independentVarRef>"), std::string::npos)
        << e.what();
  }
}

TEST(DaveMlUnits, MapsS119UnitStringsOntoSi) {
  EXPECT_EQ(DaveMlUnitToCore("ft_s", ""), "ft/s");
  EXPECT_EQ(DaveMlUnitToCore("slugft2", ""), "slug*ft^2");
  EXPECT_EQ(DaveMlUnitToCore("ftlbf", ""), "ft*lbf");
  EXPECT_EQ(DaveMlUnitToCore("_rad", ""), "1/rad");
  EXPECT_EQ(DaveMlUnitToCore("ft_s2", ""), "ft/s^2");
  EXPECT_EQ(DaveMlSiUnit("s_rad", ""), "s/rad");
  EXPECT_EQ(DaveMlSiUnit("nd", ""), "1");
  EXPECT_EQ(DaveMlSiUnit("lbf", ""), "kg*m/s^2");
  EXPECT_DOUBLE_EQ(DaveMlUnitToSi("deg", "").scale, M_PI / 180.0);
  EXPECT_DOUBLE_EQ(DaveMlUnitToSi("ft_s", "").scale, 0.3048);
  EXPECT_DOUBLE_EQ(DaveMlUnitToSi("pct", "").scale, 0.01);
  EXPECT_DOUBLE_EQ(DaveMlUnitToSi("slug_ft3", "").scale, 14.593902937206364 / std::pow(0.3048, 3));
  EXPECT_DOUBLE_EQ(DaveMlUnitToSi("deg_rad", "").scale, M_PI / 180.0);
  EXPECT_THROW(DaveMlUnitToCore("furlong_fortnight", "x.dml:3"), InputError);
}

}  // namespace
}  // namespace aeroid
