// A DAVE-ML (AIAA S-119) model, parsed and compiled once, evaluated fast with
// SI inputs and outputs and, on request, the exact Jacobian of the outputs
// with respect to the inputs (forward-mode automatic differentiation).
//
//   DaveMlModel aero = LoadDaveMl("F16_aero.dml");    // InputError on bad content
//   int alpha = aero.InputIndex("angleOfAttack");      // standard name or varID
//   int cx = aero.OutputIndex("aeroBodyForceCoefficient_X");
//   std::vector<double> in = aero.default_inputs_si(), out(aero.num_outputs());
//   in[alpha] = 0.1;                                   // rad
//   aero.Evaluate(in.data(), out.data());
//   std::vector<double> jac(aero.num_outputs() * aero.num_inputs());  // row-major
//   aero.EvaluateWithJacobian(in.data(), out.data(), jac.data());
//
// Inputs are the variableDefs marked isInput (and, as in DAVE-ML 1.x, any
// variable with neither calculation, table nor initialValue); outputs are those
// marked isOutput (every computed variable if none is marked). Units convert at
// this boundary: a "deg" input is given in rad, a "ft_s" one in m/s, a "pct"
// one as a fraction, a "lbf" output comes back in N.
//
// Evaluate and EvaluateWithJacobian are const and thread-safe: scratch space
// lives on the stack (or in a caller-owned DaveMlWorkspace, for very large
// models or to avoid the stack copy).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/units.h"
#include "model/daveml_document.h"
#include "model/daveml_plan.h"

namespace aeroid {

// Scratch space for one evaluating thread.
class DaveMlWorkspace {
 public:
  DaveMlWorkspace() = default;

 private:
  friend class DaveMlModel;
  std::vector<double> registers_, tangents_;
  std::vector<SearchResult> searches_;
};

// What a model exposes at its boundary about one input or output.
struct DaveMlSignal {
  std::string name;      // S-119 standard name (the variableDef name attribute)
  std::string var_id;    // the variableDef varID
  std::string units;     // as in the file, e.g. "ft_s"
  std::string si_unit;   // e.g. "m/s"
  UnitConversion to_si;  // file units -> SI
};

class DaveMlModel {
 public:
  DaveMlModel() = default;

  // Index of the input/output with this standard name or varID; -1 if absent.
  int InputIndex(std::string_view name_or_var_id) const;
  int OutputIndex(std::string_view name_or_var_id) const;

  int num_inputs() const { return static_cast<int>(inputs_.size()); }
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  std::vector<std::string> input_names() const;
  std::vector<std::string> output_names() const;
  std::string input_unit_si(int i) const { return inputs_.at(i).si_unit; }
  std::string output_unit_si(int i) const { return outputs_.at(i).si_unit; }
  const DaveMlSignal& input(int i) const { return inputs_.at(i); }
  const DaveMlSignal& output(int i) const { return outputs_.at(i); }
  // initialValue of each input in SI (0 where the file gives none).
  const std::vector<double>& default_inputs_si() const { return default_inputs_si_; }

  // outputs_si[num_outputs()] from inputs_si[num_inputs()].
  void Evaluate(const double* inputs_si, double* outputs_si) const;
  void Evaluate(const double* inputs_si, double* outputs_si, DaveMlWorkspace* workspace) const;
  // Also d outputs_si / d inputs_si, row-major num_outputs() x num_inputs().
  void EvaluateWithJacobian(const double* inputs_si, double* outputs_si,
                            double* jacobian_row_major) const;
  void EvaluateWithJacobian(const double* inputs_si, double* outputs_si, double* jacobian_row_major,
                            DaveMlWorkspace* workspace) const;
  // Only the columns of inputs wanted[0..num_wanted) (row-major num_outputs()
  // x num_wanted): forward mode on those lanes alone, with the same numbers
  // as the full Jacobian's columns.
  void EvaluateWithJacobianOf(const double* inputs_si, double* outputs_si, const int* wanted,
                              int num_wanted, double* jacobian_row_major) const;
  void EvaluateWithJacobianOf(const double* inputs_si, double* outputs_si, const int* wanted,
                              int num_wanted, double* jacobian_row_major,
                              DaveMlWorkspace* workspace) const;

  // Every variableDef's value in the file's units (checks and debugging).
  std::vector<double> EvaluateVariables(const double* inputs_si) const;
  const std::vector<std::string>& variable_ids() const { return variable_ids_; }

  const std::string& source() const { return source_; }  // file name for messages
  const std::string& title() const { return title_; }    // fileHeader name
  const DaveMlPlan& plan() const { return plan_; }
  // The file's checkData staticShots (see daveml_checkcases.h).
  const std::vector<DaveMlStaticShot>& static_shots() const { return static_shots_; }

 private:
  friend class DaveMlCompiler;
  void RunWith(const double* inputs_si, double* regs, SearchResult* searches) const;
  // The Jacobian's columns of wanted[0..num_wanted), or all with a null
  // `wanted`; in `ws`, or on the stack without one.
  void JacobianOf(const double* inputs_si, double* outputs_si, const int* wanted, int num_wanted,
                  double* jacobian_row_major, DaveMlWorkspace* ws) const;

  DaveMlPlan plan_;
  std::vector<DaveMlSignal> inputs_, outputs_;
  std::vector<double> default_inputs_si_;
  std::vector<std::string> variable_ids_;
  std::vector<DaveMlStaticShot> static_shots_;
  std::string source_, title_;
};

// Reads, checks and compiles a DAVE-ML file. Throws InputError naming the
// file, line and element of anything malformed or unsupported.
DaveMlModel LoadDaveMl(const std::string& path);
// The same from text in memory; `source_name` stands for the file in messages.
DaveMlModel ParseDaveMl(std::string_view xml_text, const std::string& source_name);

}  // namespace aeroid
