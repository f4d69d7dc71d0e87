// aeroid-ingest: raw flight-test files -> canonical maneuver artifacts.
//   aeroid-ingest --map workflows/channel_maps/hfb320.toml --output out/hfb320
//       ../shared/data/flight/hfb320      (one command line)
//   aeroid-ingest --config workflow.toml            # options from its [ingest] table
// Every IngestOptions field is a flag of its own name (stage_cli.h); flags
// override the config. Exit codes: 0 all files ingested, 1 some failed,
// 2 bad usage, 3 bad input (nothing ingested).
#include <cstdio>

#include "stage_cli.h"
#include "stages/ingest.h"

int main(int argc, char** argv) {
  using namespace aeroid;
  StageCli<IngestOptions> cli({"ingest",
                               "aeroid ingest: read raw maneuver files through a channel map, "
                               "check them and write one maneuver artifact (.h5) per maneuver",
                               "inputs",
                               false,
                               {{"channel_map", "-m"},
                                {"channel_map", "--map"},
                                {"output", "-o"},
                                {"recursive", "-r"},
                                {"num_threads", "-j"},
                                {"num_threads", "--threads"}}});
  if (int code; !cli.Parse(argc, argv, &code)) return code;
  return StageMain("aeroid-ingest", [&] {
    const IngestSummary summary = RunIngest(cli.Resolve());
    std::printf("%s\n", summary.BriefReport().c_str());
    std::fflush(stdout);
    std::fputs(summary.FailureReport().c_str(), stderr);
    if (summary.outcome.succeeded == 0) return static_cast<int>(kExitNothingDone);
    return static_cast<int>(summary.outcome.ok() ? kExitOk : kExitSomeFailed);
  });
}
