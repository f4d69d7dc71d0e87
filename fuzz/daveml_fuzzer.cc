// Fuzz target: a DAVE-ML file as `aeroid model check` takes it: parse and
// compile (model/daveml_model.h), run its check cases, and evaluate the model
// with its exact Jacobian at the default inputs.
#include <vector>

#include "fuzz_support.h"
#include "model/daveml_checkcases.h"
#include "model/daveml_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace aeroid;
  const std::string_view text = fuzz::AsText(data, size);
  fuzz::Expect([&] {
    const DaveMlModel model = ParseDaveMl(text, "fuzz.dml");
    fuzz::Expect([&] {
      const StaticShotReport report = CheckStaticShots(model);
      (void)report.BriefReport();
      (void)report.FullReport();
    });
    const std::vector<double> in = model.default_inputs_si();
    std::vector<double> out(model.num_outputs());
    std::vector<double> jac(static_cast<size_t>(model.num_outputs()) * model.num_inputs());
    if (in.size() != static_cast<size_t>(model.num_inputs())) __builtin_trap();
    model.Evaluate(in.data(), out.data());
    model.EvaluateWithJacobian(in.data(), out.data(), jac.data());
  });
  return 0;
}
