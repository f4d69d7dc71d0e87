// Fuzz target: channel-map TOML (io/channel_map.h): parsing and checking the
// map, then the questions the ingest asks it about a data file.
#include "fuzz_support.h"
#include "io/channel_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace aeroid;
  const std::string text(fuzz::AsText(data, size));
  fuzz::Expect([&] {
    const ChannelMap map = ParseChannelMap(text, "fuzz.toml");
    for (const char* file : {"raw/hfb320_1_10.asc", "raw/fAttasElv1.mat", "m0001_fdata_1.csv"}) {
      (void)map.FormatFor(file);
      (void)map.Includes(file);
      fuzz::Expect([&] { (void)map.TimeFileFor(file); });
      fuzz::Expect([&] { (void)map.MatVariablesFor(file); });
    }
  });
  return 0;
}
