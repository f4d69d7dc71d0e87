// The optional archive manifest (layout in schemas/manifest.md): per raw file,
// what the data file cannot say itself: the maneuver type, the nominal flight
// condition (Mach, altitude) and the aircraft configuration. CSV or TOML:
//   file,maneuver_type,mach,altitude,altitude_unit,configuration
//   m0001.csv,doublet_pitch,0.62,20000,ft,flaps=up;stores=clean
// Entries are found by the data file's path (relative to the manifest's folder).
//   Manifest man = ReadManifest("archive/manifest.csv");
//   if (const ManifestEntry* e = man.Find("archive/m0001.csv")) ... e->mach ...
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace aeroid {

struct ManifestEntry {
  std::string file;           // as written in the manifest
  std::string maneuver_type;  // "" if not given
  std::optional<double> mach;
  std::optional<double> altitude;  // m
  std::map<std::string, std::string> configuration;
  std::string where;  // "manifest.csv:4"
};

struct Manifest {
  std::string path;
  std::string sha256;
  std::vector<ManifestEntry> entries;
  // The entry for a data file (matched on the normalised absolute path), or nullptr.
  const ManifestEntry* Find(const std::string& data_path) const;

  std::map<std::string, size_t> index;  // normalised absolute path -> entry
};

// Reads a .csv or .toml manifest; a bad row, value or duplicate file is an
// InputError naming the manifest, line and column.
Manifest ReadManifest(const std::string& path);

}  // namespace aeroid
