// Is a unit of work of `aeroid run` up to date? Content, not timestamps:
//  - its completion record (written by the run once the unit finished, in
//    <output>/.aeroid-run/) lists every file it wrote with its SHA-256; a
//    missing record (never run, or killed before the end), a missing output
//    or one whose content changed make the unit stale;
//  - the record also holds the options the unit ran with, as the workflow
//    gave them (a stage records in its artifact the options it used, some
//    filled from its inputs, e.g. the calibration's delays): they must equal
//    the unit's current options;
//  - each artifact's provenance (read back with ArtifactReader) must name the
//    current aeroid version, every input it records must still have the
//    SHA-256 recorded (raw data, channel map, maneuvers, calibration,
//    aircraft config, DAVE-ML files ...), and the aircraft config it records
//    must be the workflow's.
// Each check returns "" when nothing is stale, else the first reason found,
// in words for the run's log ("input raw/m0003.csv changed").
//   FileHashes hashes;
//   std::string why = RecordStaleReason(record, &hashes);
//   if (why.empty()) why = ProvenanceStaleReason(artifact, expected, &hashes);
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/options.h"

namespace aeroid {

// SHA-256 of files, each read once per run; Forget a file the run rewrites.
class FileHashes {
 public:
  // "" if the file is absent or cannot be read.
  const std::string& Of(const std::string& path);
  void Forget(const std::string& path) { hashes_.erase(path); }

 private:
  std::map<std::string, std::string> hashes_;
};

struct OutputRecord {
  std::string path;    // absolute
  std::string sha256;  // of its content when the unit finished
};

// What the run writes when a unit has finished: its outputs and how many of
// its items failed (a stage that went on past bad maneuvers), with the lines.
struct CompletionRecord {
  std::string unit;  // "ingest/m0001_doublet", "kinematic", ...
  std::vector<OutputRecord> outputs;
  // Inputs the run hashed itself, where the stage's provenance does not
  // record them (the validation artifact does not name the aircraft config).
  std::vector<OutputRecord> inputs;
  std::vector<OptionField> options;  // name and value of each, as given to the stage
  std::vector<std::string> failures;
};

// nullopt if absent; a record that cannot be parsed counts as absent (it is
// rewritten by the next run of the unit).
std::optional<CompletionRecord> ReadCompletionRecord(const std::string& path);
// Atomic (temporary file, fsync, rename); the folder is created if needed.
void WriteCompletionRecord(const std::string& path, const CompletionRecord& record);

// The record's outputs and inputs against the files, its options against
// `options`: "" if each file exists with its hash and every option is the same.
std::string RecordStaleReason(const CompletionRecord& record,
                              const std::vector<OptionField>& options, FileHashes* hashes);

// What an artifact's provenance must say for the unit to be up to date.
struct ExpectedProvenance {
  std::string schema;
  int schema_version = 0;
  std::string aircraft;              // the aircraft config recorded, "" = none expected
};
std::string ProvenanceStaleReason(const std::string& artifact, const ExpectedProvenance& expected,
                                  FileHashes* hashes);

}  // namespace aeroid
