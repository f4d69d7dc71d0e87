// A named vector function with an exact Jacobian: the interface through which
// an Aircraft evaluates its baseline aerodynamics, its engine, its mass
// properties and the identified increment. A DAVE-ML file is one
// (model/daveml_coefficient_model.h); the spline increment is another; tests
// define small analytic ones.
//
// Inputs and outputs are SI and addressed by name. The Aircraft binds each
// input to a flight-condition variable or an aircraft input channel (see
// model/aircraft_inputs.h) and reads the outputs it needs by name.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace aeroid {

class CoefficientModel {
 public:
  virtual ~CoefficientModel() = default;
  virtual int num_inputs() const = 0;
  virtual int num_outputs() const = 0;
  // Index of the input / output of that name, -1 if absent.
  virtual int InputIndex(const std::string& name) const = 0;
  virtual int OutputIndex(const std::string& name) const = 0;
  virtual std::vector<std::string> input_names() const = 0;
  // The file or object the model came from, for messages.
  virtual std::string source() const = 0;
  // outputs[num_outputs()] from inputs[num_inputs()] (SI).
  virtual void Evaluate(const double* inputs, double* outputs) const = 0;
  // Also d outputs / d inputs, row-major num_outputs() x num_inputs().
  virtual void EvaluateWithJacobian(const double* inputs, double* outputs,
                                    double* jacobian_row_major) const = 0;
  // Also d outputs / d inputs[wanted[q]] only, row-major num_outputs() x
  // num_wanted: the columns of the full Jacobian a caller reads (inputs
  // bound to the flight condition, not to control channels). This default
  // forms the whole Jacobian and picks; a model can do less work.
  virtual void EvaluateWithJacobianOf(const double* inputs, double* outputs, const int* wanted,
                                      int num_wanted, double* jacobian_row_major) const;
  // True only for a model whose every output is 0 at every input (the null
  // baseline): the equations of motion then skip evaluating it, which gives
  // the same sums (adding +0 to a sum that starts at +0 changes no bit).
  virtual bool IsIdenticallyZero() const { return false; }
};

}  // namespace aeroid
