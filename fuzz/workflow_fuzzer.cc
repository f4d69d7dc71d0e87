// Fuzz target: the workflow file of `aeroid run` (workflow/workflow.h), with
// every stage table and its options, read from a scratch folder because the
// paths in it are relative to the file.
#include "fuzz_support.h"
#include "workflow/workflow.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace aeroid;
  const std::string path = fuzz::WriteScratchFile("workflow.toml", data, size);
  fuzz::Expect([&] {
    const Workflow w = ReadWorkflow(path);
    for (int s = 0; s < kNumWorkflowStages; ++s) (void)w.Enabled(static_cast<WorkflowStage>(s));
  });
  return 0;
}
