// A DAVE-ML model (model/daveml_model.h) seen through the CoefficientModel
// interface, so that an Aircraft can bind and evaluate it.
//   auto aero = std::make_shared<DaveMlCoefficientModel>(LoadDaveMl("F16_aero.dml"));
#pragma once

#include <utility>

#include "model/coefficient_model.h"
#include "model/daveml_model.h"

namespace aeroid {

// A DAVE-ML model as a CoefficientModel.
class DaveMlCoefficientModel final : public CoefficientModel {
 public:
  explicit DaveMlCoefficientModel(DaveMlModel model) : model_(std::move(model)) {}
  int num_inputs() const override { return model_.num_inputs(); }
  int num_outputs() const override { return model_.num_outputs(); }
  int InputIndex(const std::string& name) const override { return model_.InputIndex(name); }
  int OutputIndex(const std::string& name) const override { return model_.OutputIndex(name); }
  std::vector<std::string> input_names() const override { return model_.input_names(); }
  std::string source() const override { return model_.source(); }
  void Evaluate(const double* in, double* out) const override { model_.Evaluate(in, out); }
  void EvaluateWithJacobian(const double* in, double* out, double* jac) const override {
    model_.EvaluateWithJacobian(in, out, jac);
  }
  void EvaluateWithJacobianOf(const double* in, double* out, const int* wanted, int num_wanted,
                              double* jac) const override {
    model_.EvaluateWithJacobianOf(in, out, wanted, num_wanted, jac);
  }
  const DaveMlModel& daveml() const { return model_; }

 private:
  DaveMlModel model_;
};

}  // namespace aeroid
