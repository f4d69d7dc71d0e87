// The IncrementModel seen through the CoefficientModel interface.
#include "estimation/increment_binding.h"

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "model/increment_forces.h"

namespace aeroid {
namespace {

bool IsDerived(IncrementVariable v) { return VariableInfo(v).derived; }

// The primary variables a model reads (derived ones replaced by p, q, r, V).
std::vector<IncrementVariable> PrimaryVariables(const IncrementModel& model) {
  std::vector<bool> used(kIncrementVariableCount, false);
  auto mark = [&](IncrementVariable v) {
    if (!IsDerived(v)) {
      used[static_cast<int>(v)] = true;
      return;
    }
    used[static_cast<int>(IncrementVariable::kAirspeed)] = true;
    if (v == IncrementVariable::kPHat) used[static_cast<int>(IncrementVariable::kP)] = true;
    if (v == IncrementVariable::kQHat) used[static_cast<int>(IncrementVariable::kQ)] = true;
    if (v == IncrementVariable::kRHat) used[static_cast<int>(IncrementVariable::kR)] = true;
    if (v == IncrementVariable::kPStabHat || v == IncrementVariable::kRStabHat) {
      used[static_cast<int>(IncrementVariable::kP)] = true;
      used[static_cast<int>(IncrementVariable::kR)] = true;  // alpha is always used
    }
  };
  for (int t = 0; t < model.term_count(); ++t) {
    const IncrementTermSpec& term = model.term(t);
    for (const SplineInput& in : term.inputs) mark(in.variable);
    for (int f = 0; f < term.multiplier.factor_count(); ++f)
      mark(term.multiplier.factor(f).variable);
  }
  // The body-axis rotation needs alpha; the low-Mach switch needs mach; the
  // derived rates divide by the airspeed (and their chain rule by its
  // square), so a model of constants only must see it too, or 0 * inf
  // makes its Jacobian NaN.
  used[static_cast<int>(IncrementVariable::kAlpha)] = true;
  used[static_cast<int>(IncrementVariable::kAirspeed)] = true;
  if (model.spec().mach_switch) used[static_cast<int>(IncrementVariable::kMach)] = true;
  std::vector<IncrementVariable> out;
  for (int i = 0; i < kIncrementVariableCount; ++i)
    if (used[i]) out.push_back(static_cast<IncrementVariable>(i));
  return out;
}

class IncrementCoefficientModel final : public CoefficientModel {
 public:
  IncrementCoefficientModel(const IncrementModel& model, std::span<const double> theta)
      : model_(model), theta_(theta.begin(), theta.end()), inputs_(PrimaryVariables(model)) {
    AEROID_CHECK(static_cast<int>(theta_.size()) == model.parameter_count());
  }
  int num_inputs() const override { return static_cast<int>(inputs_.size()); }
  int num_outputs() const override { return 6; }
  int InputIndex(const std::string& name) const override {
    for (size_t i = 0; i < inputs_.size(); ++i)
      if (VariableInfo(inputs_[i]).name == name) return static_cast<int>(i);
    return -1;
  }
  int OutputIndex(const std::string& name) const override {
    static const char* kNames[6] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};
    for (int i = 0; i < 6; ++i)
      if (name == kNames[i]) return i;
    return -1;
  }
  std::vector<std::string> input_names() const override {
    std::vector<std::string> names;
    for (IncrementVariable v : inputs_) names.emplace_back(VariableInfo(v).name);
    return names;
  }
  std::string source() const override { return "increment " + model_.spec().name; }
  void Evaluate(const double* in, double* out) const override { Run(in, out, nullptr); }
  void EvaluateWithJacobian(const double* in, double* out, double* jac) const override {
    Run(in, out, jac);
  }

 private:
  void Run(const double* in, double* out, double* jac) const {
    // The scratch is per thread and per binding: keyed by this binding's
    // serial number, not by the model's address, which a later model may
    // reuse with another layout.
    thread_local std::uint64_t owner = 0;
    thread_local IncrementEvaluation eval;
    if (owner != serial_) {
      eval = model_.MakeEvaluation();
      owner = serial_;
    }
    IncrementVariables v;
    for (size_t i = 0; i < inputs_.size(); ++i) v[inputs_[i]] = in[i];
    model_.FillDerivedVariables(&v);
    if (!jac) {  // the coefficients alone: no derivatives, no rotation of them
      model_.EvaluateCoefficients(v, theta_, &eval);
      const Eigen::Map<const Eigen::Matrix<double, kCoefficientCount, 1>> c(eval.coefficient.data());
      const Eigen::Matrix<double, 6, 1> body =
          BodyFromCoefficients(v[IncrementVariable::kAlpha]) * c;
      for (int r = 0; r < 6; ++r) out[r] = body[r];
      return;
    }
    model_.Evaluate(v, theta_, &eval);
    const BodyIncrement body = ToBodyAxes(eval, v);
    for (int r = 0; r < 6; ++r) out[r] = body.coefficient[r];
    VariableJacobian<6> d = body.d_coefficient_d_variable;  // fixed size: no allocation
    ChainDerivedVariables(model_.reference(), v, d);
    const int ni = num_inputs();
    for (int r = 0; r < 6; ++r)
      for (int i = 0; i < ni; ++i) jac[r * ni + i] = d(r, static_cast<int>(inputs_[i]));
  }

  inline static std::atomic<std::uint64_t> next_serial_{0};
  const std::uint64_t serial_ = ++next_serial_;
  const IncrementModel& model_;
  std::vector<double> theta_;
  std::vector<IncrementVariable> inputs_;
};

}  // namespace

Aircraft WithIncrement(const Aircraft& aircraft, const IncrementModel& model,
                       std::span<const double> theta) {
  Aircraft out = aircraft;
  auto coefficients = std::make_shared<IncrementCoefficientModel>(model, theta);
  out.increment = BindModel(coefficients, {}, {"CX", "CY", "CZ", "Cl", "Cm", "Cn"},
                            "increment of " + aircraft.name, &out);
  out.increment_axes = CoefficientAxes::kBody;
  return out;
}

IncrementVariables IncrementVariablesAt(const Aircraft& aircraft, const IncrementModel& model,
                                        const FlightCondition<double>& fc, const InputVector& u) {
  IncrementVariables v;
  v[IncrementVariable::kAlpha] = fc[FlightVariable::kAlpha];
  v[IncrementVariable::kBeta] = fc[FlightVariable::kBeta];
  v[IncrementVariable::kMach] = fc[FlightVariable::kMach];
  v[IncrementVariable::kQbar] = fc[FlightVariable::kQbar];
  v[IncrementVariable::kAirspeed] = fc[FlightVariable::kAirspeed];
  v[IncrementVariable::kP] = fc[FlightVariable::kP];
  v[IncrementVariable::kQ] = fc[FlightVariable::kQ];
  v[IncrementVariable::kR] = fc[FlightVariable::kR];
  for (const IncrementVariableInfo& info : IncrementVariableTable()) {
    if (info.derived || static_cast<int>(info.id) <= static_cast<int>(IncrementVariable::kR))
      continue;
    const int i = aircraft.InputIndex(info.name);
    if (i >= 0) v[info.id] = u[i];
  }
  model.FillDerivedVariables(&v);
  return v;
}

}  // namespace aeroid
