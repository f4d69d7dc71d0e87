// A small analytic aircraft for the dynamics tests: smooth nonlinear
// polynomial aerodynamic coefficients in body axes and an engine whose thrust
// follows power lever, density and Mach, both with exact Jacobians (by Jet),
// bound to an Aircraft the way a config would bind DAVE-ML models.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ceres/jet.h>

#include "model/aircraft.h"
#include "model/coefficient_model.h"

namespace aeroid::testing {

// y = F(x) with named inputs/outputs; the Jacobian by forward-mode Jets.
template <typename Fn>
class AnalyticModel final : public CoefficientModel {
 public:
  AnalyticModel(std::vector<std::string> in, std::vector<std::string> out, Fn fn)
      : in_(std::move(in)), out_(std::move(out)), fn_(fn) {}
  int num_inputs() const override { return static_cast<int>(in_.size()); }
  int num_outputs() const override { return static_cast<int>(out_.size()); }
  int InputIndex(const std::string& n) const override { return Find(in_, n); }
  int OutputIndex(const std::string& n) const override { return Find(out_, n); }
  std::vector<std::string> input_names() const override { return in_; }
  std::string source() const override { return "analytic test model"; }
  void Evaluate(const double* x, double* y) const override { fn_(x, y); }
  void EvaluateWithJacobian(const double* x, double* y, double* jac) const override {
    using J = ceres::Jet<double, 16>;
    const int n = num_inputs(), m = num_outputs();
    std::vector<J> xj(n), yj(m);
    for (int i = 0; i < n; ++i) xj[i] = J(x[i], i);
    fn_(xj.data(), yj.data());
    for (int k = 0; k < m; ++k) {
      y[k] = yj[k].a;
      for (int i = 0; i < n; ++i) jac[k * n + i] = yj[k].v[i];
    }
  }

 private:
  static int Find(const std::vector<std::string>& v, const std::string& n) {
    for (size_t i = 0; i < v.size(); ++i)
      if (v[i] == n) return static_cast<int>(i);
    return -1;
  }
  std::vector<std::string> in_, out_;
  Fn fn_;
};

template <typename Fn>
std::shared_ptr<const CoefficientModel> MakeAnalyticModel(std::vector<std::string> in,
                                                          std::vector<std::string> out, Fn fn) {
  return std::make_shared<AnalyticModel<Fn>>(std::move(in), std::move(out), fn);
}

struct TestAeroFn {
  template <typename T>
  void operator()(const T* x, T* y) const {
    const T &a = x[0], &b = x[1], &ph = x[2], &qh = x[3], &rh = x[4], &de = x[5], &da = x[6],
            &dr = x[7];
    y[0] = -0.04 + 0.15 * a + 2.0 * a * a - 0.05 * de * de;                         // CX
    y[1] = -0.9 * b + 0.2 * dr + 0.3 * ph;                                          // CY
    y[2] = -0.2 - 4.8 * a + 0.5 * a * a * a - 0.5 * de - 4.0 * qh;                  // CZ
    y[3] = -0.08 * b - 0.4 * ph + 0.1 * rh - 0.06 * da + 0.01 * dr;                 // Cl
    y[4] = 0.02 - 0.6 * a - 1.1 * de - 8.0 * qh + 0.3 * a * a;                      // Cm
    y[5] = 0.1 * b - 0.02 * ph - 0.25 * rh + 0.005 * da - 0.07 * dr + 0.2 * a * b;  // Cn
  }
};

struct TestEngineFn {
  template <typename T>
  void operator()(const T* x, T* y) const {
    using std::pow;
    const T thrust = 60000.0 * x[0] * pow(x[1] / 1.225, 0.7) * (1.0 + 0.2 * x[2]);
    y[0] = thrust;
    y[1] = T(0.0);
    y[2] = 0.02 * thrust;
    y[3] = T(0.0);
    y[4] = -0.05 * thrust;
    y[5] = T(0.0);
  }
};

// The analytic aircraft: 9 t, Ixz = 1300 kg m^2, S 28 m^2, b 9.5 m, cbar 3.5 m.
inline Aircraft MakeTestAircraft() {
  Aircraft ac;
  ac.name = "analytic test aircraft";
  ac.geometry.wing_area_m2 = 28.0;
  ac.geometry.span_m = 9.5;
  ac.geometry.chord_m = 3.5;
  ac.geometry.aero_reference_rel_cg_m = Eigen::Vector3d(0.2, 0.0, 0.1);
  ac.mass = MassProperties::FromComponents(9000.0, 12000.0, 75000.0, 85000.0, 1300.0);
  for (const char* c : {"delta_e", "delta_a", "delta_r", "power_lever"}) ac.AddInput(c, 0.0);
  ac.baseline = BindModel(MakeAnalyticModel({"alpha", "beta", "p_hat", "q_hat", "r_hat", "delta_e",
                                             "delta_a", "delta_r"},
                                            {"CX", "CY", "CZ", "Cl", "Cm", "Cn"}, TestAeroFn{}),
                          {}, {"CX", "CY", "CZ", "Cl", "Cm", "Cn"}, "test aero", &ac);
  ac.engine.kind = EngineModel::Kind::kModel;
  ac.engine.model = BindModel(
      MakeAnalyticModel({"PLA", "rho", "mach"}, {"FX", "FY", "FZ", "L", "M", "N"}, TestEngineFn{}),
      {{"PLA", "power_lever"}, {"rho", "density"}}, {"FX", "FY", "FZ", "L", "M", "N"},
      "test engine", &ac);
  ac.engine.model_reference_rel_cg_m = Eigen::Vector3d(-4.0, 0.0, 0.3);
  return ac;
}

}  // namespace aeroid::testing
