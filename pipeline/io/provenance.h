// Provenance that every aeroid artifact carries: which stage made it, from which
// inputs (each with its SHA-256), with which options, by which tool version
// (added by the writer). Options arrive as the generic field list of the
// Options visitor, so one struct serves every stage:
//   Provenance p{"ingest", {{"raw/m001.csv", Sha256OfFile("raw/m001.csv")}},
//   OptionFields(options)};
#pragma once

#include <string>
#include <vector>

#include "core/options.h"

namespace aeroid {

struct InputRecord {
  std::string path;    // as given by the user
  std::string sha256;  // of the file's content
  std::string role;    // e.g. "raw_data", "channel_map", "model", "maneuver"
};

struct Provenance {
  std::string stage;                 // "ingest", "kinematic", ...
  std::vector<InputRecord> inputs;   // in a deterministic order
  std::vector<OptionField> options;  // OptionFields(options) of the stage
};

}  // namespace aeroid
