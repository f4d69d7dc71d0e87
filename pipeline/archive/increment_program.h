// The identified increment (an IncrementModel with its knot values) as an
// export Program (program.h): the same arithmetic as IncrementModel::Evaluate
// followed by ToBodyAxes (model/increment_forces.h), written out step by step
// so that DAVE-ML and C can carry it. Each natural cubic spline basis weight
// is a piecewise cubic in its (clamped) input, with the knot-to-curvature map
// of NaturalCubicSpline as numbers; the low-Mach regime, the derived rates
// (p_hat ... the stability-axis p' and r') and the multipliers follow the
// model. The program's inputs are the primary variables the model reads (SI),
// its outputs the six body-axis increment coefficients CX CY CZ Cl Cm Cn.
//
//   IncrementProgram p = BuildIncrementProgram(model, values);
//   std::vector<double> c = EvaluateProgramOutputs(p.program, inputs);
//   std::array<double, 6> ref = EvaluateIncrementBody(model, values, p.variables, inputs);
#pragma once

#include <array>
#include <span>
#include <vector>

#include "archive/program.h"
#include "model/increment_model.h"

namespace aeroid {

struct IncrementProgram {
  Program program;
  // program.inputs[i] is the value of variables[i] (SI).
  std::vector<IncrementVariable> variables;
};

// `values`: model.parameter_count() knot values (the model artifact's).
IncrementProgram BuildIncrementProgram(const IncrementModel& model, std::span<const double> values);

// aeroid's own evaluation at the same inputs: IncrementModel::Evaluate with the
// derived variables filled, then ToBodyAxes. The reference every export is
// checked against.
std::array<double, 6> EvaluateIncrementBody(const IncrementModel& model,
                                            std::span<const double> values,
                                            const std::vector<IncrementVariable>& variables,
                                            const std::vector<double>& inputs);

// The primary variables a model reads (derived ones replaced by p, q, r,
// airspeed and alpha), always alpha (the axis rotation) and, with a
// mach_switch, mach.
std::vector<IncrementVariable> IncrementInputVariables(const IncrementModel& model);

// S-119 standard name and DAVE-ML unit of a primary variable ("angleOfAttack", "rad").
const char* StandardVariableName(IncrementVariable v);
const char* DaveMlVariableUnits(IncrementVariable v);

}  // namespace aeroid
