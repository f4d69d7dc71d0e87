// Every supported MathML operator evaluates to its closed form, and its exact
// derivative (forward-mode through the plan) matches central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/numeric_diff.h"
#include "model/daveml_model.h"

namespace aeroid {
namespace {

struct Case {
  std::string math;  // MathML over inputs x and y
  std::function<double(double, double)> expected;
};

// Inputs x, y (dimensionless) and one output per case, "out<i>".
std::string FileWith(const std::vector<Case>& cases) {
  std::string text =
      "<?xml version=\"1.0\"?>\n<DAVEfunc>\n"
      "<variableDef name=\"x\" varID=\"x\" units=\"nd\"><isInput/></variableDef>\n"
      "<variableDef name=\"y\" varID=\"y\" units=\"nd\"><isInput/></variableDef>\n";
  for (size_t i = 0; i < cases.size(); ++i)
    text += "<variableDef name=\"out" + std::to_string(i) + "\" varID=\"out" + std::to_string(i) +
            "\" units=\"nd\"><calculation><math xmlns=\"http://www.w3.org/1998/Math/MathML\">" +
            cases[i].math + "</math></calculation><isOutput/></variableDef>\n";
  return text + "</DAVEfunc>\n";
}

std::string Apply(const std::string& op, const std::string& args) {
  return "<apply><" + op + "/>" + args + "</apply>";
}
const std::string X = "<ci>x</ci>", Y = "<ci>y</ci>";

std::vector<Case> Cases() {
  return {
      {Apply("plus", X + Y + "<cn>1.5</cn>"), [](double x, double y) { return x + y + 1.5; }},
      {Apply("minus", X + Y), [](double x, double y) { return x - y; }},
      {Apply("minus", X), [](double x, double) { return -x; }},
      {Apply("times", X + Y + X), [](double x, double y) { return x * y * x; }},
      {Apply("divide", X + Y), [](double x, double y) { return x / y; }},
      {Apply("power", X + "<cn>2</cn>"), [](double x, double) { return x * x; }},
      {Apply("power", Y + X), [](double x, double y) { return std::pow(y, x); }},
      {Apply("abs", X), [](double x, double) { return std::abs(x); }},
      {Apply("min", X + Y + "<cn>0.3</cn>"),
       [](double x, double y) {
         return std::min({x, y, 0.3});
       }},
      {Apply("max", X + Y), [](double x, double y) { return std::max(x, y); }},
      {Apply("sin", X), [](double x, double) { return std::sin(x); }},
      {Apply("cos", X), [](double x, double) { return std::cos(x); }},
      {Apply("tan", X), [](double x, double) { return std::tan(x); }},
      {Apply("sec", X), [](double x, double) { return 1.0 / std::cos(x); }},
      {Apply("csc", Y), [](double, double y) { return 1.0 / std::sin(y); }},
      {Apply("cot", Y), [](double, double y) { return 1.0 / std::tan(y); }},
      {Apply("arcsin", Apply("divide", X + "<cn>3</cn>")),
       [](double x, double) { return std::asin(x / 3); }},
      {Apply("arccos", Apply("divide", X + "<cn>3</cn>")),
       [](double x, double) { return std::acos(x / 3); }},
      {Apply("arctan", X), [](double x, double) { return std::atan(x); }},
      {"<apply><csymbol definitionURL=\"http://daveml.org/function_spaces.html#atan2\" "
       "encoding=\"text\">atan2</csymbol>" +
           X + Y + "</apply>",
       [](double x, double y) { return std::atan2(x, y); }},
      {Apply("sinh", X), [](double x, double) { return std::sinh(x); }},
      {Apply("cosh", X), [](double x, double) { return std::cosh(x); }},
      {Apply("tanh", X), [](double x, double) { return std::tanh(x); }},
      {Apply("exp", X), [](double x, double) { return std::exp(x); }},
      {Apply("ln", Y), [](double, double y) { return std::log(y); }},
      {Apply("log", Y), [](double, double y) { return std::log10(y); }},
      {"<apply><log/><logbase><cn>2</cn></logbase>" + Y + "</apply>",
       [](double, double y) { return std::log2(y); }},
      {Apply("root", Y), [](double, double y) { return std::sqrt(y); }},
      {"<apply><root/><degree><cn>3</cn></degree>" + Y + "</apply>",
       [](double, double y) { return std::cbrt(y); }},
      {Apply("floor", Apply("times", X + "<cn>3</cn>")),
       [](double x, double) { return std::floor(3 * x); }},
      {Apply("ceiling", Apply("times", X + "<cn>3</cn>")),
       [](double x, double) { return std::ceil(3 * x); }},
      {Apply("times", "<pi/><exponentiale/>" + X), [](double x, double) { return M_PI * M_E * x; }},
      {"<cn type=\"e-notation\">1.5<sep/>-3</cn>", [](double, double) { return 1.5e-3; }},
      {"<cn type=\"rational\">1<sep/>4</cn>", [](double, double) { return 0.25; }},
      // Piecewise with comparisons and logic: the chosen branch and its derivative.
      {"<piecewise><piece>" + Apply("times", X + Y) +
           Apply("and", Apply("lt", X + Y) + Apply("ge", Y + "<cn>0</cn>")) + "</piece><piece>" +
           Apply("minus", X + Y) +
           Apply("or", Apply("gt", X + "<cn>0.5</cn>") + Apply("eq", X + Y)) +
           "</piece><otherwise>" + Apply("sin", Y) + "</otherwise></piecewise>",
       [](double x, double y) {
         return (x < y && y >= 0) ? x * y : (x > 0.5 || x == y) ? x - y : std::sin(y);
       }},
      {"<apply><piecewise><piece><cn>1</cn>" + Apply("not", Apply("le", X + Y)) +
           "</piece><piece><cn>2</cn>" + Apply("neq", X + "<cn>0.1</cn>") +
           "</piece><otherwise><cn>3</cn></otherwise></piecewise></apply>",
       [](double x, double y) { return !(x <= y)  ? 1.0
                                       : x != 0.1 ? 2.0
                                                  : 3.0; }},
      {Apply("lt", X + Y + "<cn>2</cn>"),
       [](double x, double y) { return (x < y && y < 2) ? 1.0 : 0.0; }},
      {Apply("xor", Apply("gt", X + "<cn>0</cn>") + Apply("gt", Y + "<cn>1</cn>")),
       [](double x, double y) { return ((x > 0) != (y > 1)) ? 1.0 : 0.0; }},
  };
}

TEST(DaveMlMathMl, EveryOperatorEvaluatesToItsClosedForm) {
  const std::vector<Case> cases = Cases();
  DaveMlModel model = ParseDaveMl(FileWith(cases), "operators.dml");
  ASSERT_EQ(model.num_outputs(), static_cast<int>(cases.size()));
  std::vector<double> out(cases.size());
  for (double x : {-0.7, 0.2, 0.9, 1.3})
    for (double y : {0.4, 1.1, 2.5}) {
      const double in[2] = {x, y};
      model.Evaluate(in, out.data());
      for (size_t i = 0; i < cases.size(); ++i)
        EXPECT_NEAR(out[i], cases[i].expected(x, y), 1e-13 * std::max(1.0, std::abs(out[i])))
            << "case " << i << " x=" << x << " y=" << y;
    }
}

TEST(DaveMlMathMl, EveryOperatorHasTheDerivativeCentralDifferencesGive) {
  const std::vector<Case> cases = Cases();
  DaveMlModel model = ParseDaveMl(FileWith(cases), "operators.dml");
  const int m = model.num_outputs();
  auto f = [&](const Eigen::VectorXd& in) {
    Eigen::VectorXd out(m);
    model.Evaluate(in.data(), out.data());
    return out;
  };
  // Points away from every kink (floor steps at multiples of 1/3, piecewise edges).
  for (auto [x, y] : {std::pair{-0.7, 0.4}, {0.2, 1.1}, {0.9, 2.5}, {1.25, 0.45}, {0.55, 0.8}}) {
    Eigen::VectorXd in(2);
    in << x, y;
    Eigen::VectorXd out(m);
    Eigen::MatrixXd jac(m, 2);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac_rm(m, 2);
    model.EvaluateWithJacobian(in.data(), out.data(), jac_rm.data());
    jac = jac_rm;
    EXPECT_LT((out - f(in)).norm(), 1e-15);
    Eigen::MatrixXd numeric = CentralDifferenceJacobian(f, in);
    for (int i = 0; i < m; ++i)
      EXPECT_LT(MaxRelativeError(jac.row(i), numeric.row(i)), 1e-7)
          << "case " << i << " x=" << x << " y=" << y << "\n"
          << jac.row(i) << "\n"
          << numeric.row(i);
  }
}

TEST(DaveMlMathMl, FoldsConstantSubexpressionsAtCompileTime) {
  // rtd = 180/pi and its square cost no instruction; only x*rtd2 remains.
  DaveMlModel model = ParseDaveMl(
      FileWith(
          {{Apply("times", X + Apply("power", Apply("divide", "<cn>180</cn><pi/>") + "<cn>2</cn>")),
            [](double, double) { return 0.0; }}}),
      "fold.dml");
  EXPECT_EQ(model.plan().instructions.size(), 1u);
  const double in[2] = {2.0, 0.0};
  double out = 0.0;
  model.Evaluate(in, &out);
  EXPECT_NEAR(out, 2.0 * std::pow(180.0 / M_PI, 2), 1e-9);
}

}  // namespace
}  // namespace aeroid
