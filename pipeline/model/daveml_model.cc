// DaveMlModel: the SI boundary around the compiled plan (see daveml_model.h).
#include "model/daveml_model.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "model/daveml_compiler.h"
#include "model/daveml_parser.h"

namespace aeroid {
namespace {

// Scratch that fits on the stack for models up to this size (the F-16 aero
// model needs about 200 registers and 2000 tangent entries).
constexpr size_t kStackRegisters = 1024, kStackTangents = 8192, kStackSearches = 128;

}  // namespace

int DaveMlModel::InputIndex(std::string_view key) const {
  for (int i = 0; i < num_inputs(); ++i)
    if (inputs_[i].name == key || inputs_[i].var_id == key) return i;
  return -1;
}

int DaveMlModel::OutputIndex(std::string_view key) const {
  for (int i = 0; i < num_outputs(); ++i)
    if (outputs_[i].name == key || outputs_[i].var_id == key) return i;
  return -1;
}

std::vector<std::string> DaveMlModel::input_names() const {
  std::vector<std::string> names;
  for (const DaveMlSignal& s : inputs_) names.push_back(s.name);
  return names;
}

std::vector<std::string> DaveMlModel::output_names() const {
  std::vector<std::string> names;
  for (const DaveMlSignal& s : outputs_) names.push_back(s.name);
  return names;
}

void DaveMlModel::RunWith(const double* inputs_si, double* regs, SearchResult* searches) const {
  std::copy(plan_.register_template.begin(), plan_.register_template.end(), regs);
  for (size_t i = 0; i < inputs_.size(); ++i)
    regs[plan_.input_registers[i]] = inputs_[i].to_si.FromSi(inputs_si[i]);
  RunPlan(plan_, regs, searches, nullptr, 0);
}

void DaveMlModel::Evaluate(const double* inputs_si, double* outputs_si) const {
  if (plan_.register_template.size() > kStackRegisters || plan_.searches.size() > kStackSearches) {
    DaveMlWorkspace workspace;
    Evaluate(inputs_si, outputs_si, &workspace);
    return;
  }
  std::array<double, kStackRegisters> regs;
  std::array<SearchResult, kStackSearches> searches;
  RunWith(inputs_si, regs.data(), searches.data());
  for (size_t o = 0; o < outputs_.size(); ++o)
    outputs_si[o] = outputs_[o].to_si.ToSi(regs[plan_.output_registers[o]]);
}

void DaveMlModel::Evaluate(const double* inputs_si, double* outputs_si, DaveMlWorkspace* ws) const {
  ws->registers_.resize(plan_.register_template.size());
  ws->searches_.resize(plan_.searches.size());
  RunWith(inputs_si, ws->registers_.data(), ws->searches_.data());
  for (size_t o = 0; o < outputs_.size(); ++o)
    outputs_si[o] = outputs_[o].to_si.ToSi(ws->registers_[plan_.output_registers[o]]);
}

namespace {

// Forward mode on n = num_wanted tangent lanes, lane q the derivative with
// respect to input wanted[q] (every input when wanted is null). Lanes do not
// mix, so a lane's numbers are the same whichever others run beside it.
void RunJacobian(const DaveMlPlan& plan, const std::vector<DaveMlSignal>& inputs,
                 const std::vector<DaveMlSignal>& outputs, const double* inputs_si,
                 const int* wanted, int num_wanted, double* outputs_si, double* jac, double* regs,
                 SearchResult* searches, double* tangents) {
  const int ni = static_cast<int>(inputs.size());
  const int n = wanted ? num_wanted : ni;
  std::copy(plan.register_template.begin(), plan.register_template.end(), regs);
  for (int r : plan.constant_registers) std::fill_n(tangents + static_cast<size_t>(r) * n, n, 0.0);
  for (int i = 0; i < ni; ++i) {
    const int r = plan.input_registers[i];
    regs[r] = inputs[i].to_si.FromSi(inputs_si[i]);
    std::fill_n(tangents + static_cast<size_t>(r) * n, n, 0.0);
  }
  for (int q = 0; q < n; ++q) {
    const int i = wanted ? wanted[q] : q;
    tangents[static_cast<size_t>(plan.input_registers[i]) * n + q] =
        1.0 / inputs[i].to_si.scale;  // d native / d SI
  }
  RunPlan(plan, regs, searches, tangents, n);
  for (size_t o = 0; o < outputs.size(); ++o) {
    const int r = plan.output_registers[o];
    outputs_si[o] = outputs[o].to_si.ToSi(regs[r]);
    const double* row = tangents + static_cast<size_t>(r) * n;
    for (int k = 0; k < n; ++k) jac[o * n + k] = outputs[o].to_si.scale * row[k];
  }
}

}  // namespace

void DaveMlModel::EvaluateWithJacobian(const double* inputs_si, double* outputs_si,
                                       double* jacobian_row_major) const {
  JacobianOf(inputs_si, outputs_si, nullptr, num_inputs(), jacobian_row_major, nullptr);
}

void DaveMlModel::EvaluateWithJacobian(const double* inputs_si, double* outputs_si,
                                       double* jacobian_row_major, DaveMlWorkspace* ws) const {
  JacobianOf(inputs_si, outputs_si, nullptr, num_inputs(), jacobian_row_major, ws);
}

void DaveMlModel::EvaluateWithJacobianOf(const double* inputs_si, double* outputs_si,
                                         const int* wanted, int num_wanted,
                                         double* jacobian_row_major) const {
  AEROID_CHECK(num_wanted >= 0 && (wanted || num_wanted == 0));
  for (int q = 0; q < num_wanted; ++q) AEROID_CHECK(wanted[q] >= 0 && wanted[q] < num_inputs());
  static const int kNone = 0;
  JacobianOf(inputs_si, outputs_si, wanted ? wanted : &kNone, num_wanted, jacobian_row_major,
             nullptr);
}

void DaveMlModel::EvaluateWithJacobianOf(const double* inputs_si, double* outputs_si,
                                         const int* wanted, int num_wanted,
                                         double* jacobian_row_major, DaveMlWorkspace* ws) const {
  AEROID_CHECK(num_wanted >= 0 && (wanted || num_wanted == 0) && ws);
  for (int q = 0; q < num_wanted; ++q) AEROID_CHECK(wanted[q] >= 0 && wanted[q] < num_inputs());
  static const int kNone = 0;
  JacobianOf(inputs_si, outputs_si, wanted ? wanted : &kNone, num_wanted, jacobian_row_major, ws);
}

void DaveMlModel::JacobianOf(const double* inputs_si, double* outputs_si, const int* wanted,
                             int num_wanted, double* jacobian_row_major,
                             DaveMlWorkspace* ws) const {
  const size_t regs = plan_.register_template.size();
  const size_t lanes = wanted ? static_cast<size_t>(num_wanted) : inputs_.size();
  if (!ws && (regs > kStackRegisters || regs * lanes > kStackTangents ||
              plan_.searches.size() > kStackSearches)) {
    DaveMlWorkspace workspace;
    JacobianOf(inputs_si, outputs_si, wanted, num_wanted, jacobian_row_major, &workspace);
    return;
  }
  if (ws) {
    ws->registers_.resize(regs);
    ws->tangents_.resize(regs * lanes);
    ws->searches_.resize(plan_.searches.size());
    RunJacobian(plan_, inputs_, outputs_, inputs_si, wanted, num_wanted, outputs_si,
                jacobian_row_major, ws->registers_.data(), ws->searches_.data(),
                ws->tangents_.data());
    return;
  }
  std::array<double, kStackRegisters> registers;
  std::array<double, kStackTangents> tangents;
  std::array<SearchResult, kStackSearches> searches;
  RunJacobian(plan_, inputs_, outputs_, inputs_si, wanted, num_wanted, outputs_si,
              jacobian_row_major, registers.data(), searches.data(), tangents.data());
}

std::vector<double> DaveMlModel::EvaluateVariables(const double* inputs_si) const {
  DaveMlWorkspace ws;
  ws.registers_.resize(plan_.register_template.size());
  ws.searches_.resize(plan_.searches.size());
  RunWith(inputs_si, ws.registers_.data(), ws.searches_.data());
  std::vector<double> values;
  for (int r : plan_.variable_registers) values.push_back(ws.registers_[r]);
  return values;
}

DaveMlModel ParseDaveMl(std::string_view xml_text, const std::string& source_name) {
  return CompileDaveMl(ParseDaveMlDocument(xml_text, source_name));
}

DaveMlModel LoadDaveMl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the DAVE-ML file", "Check the path and permissions");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseDaveMl(text.str(), path);
}

}  // namespace aeroid
