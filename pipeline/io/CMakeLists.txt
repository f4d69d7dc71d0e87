# Layer 2, io: HDF5 artifacts (atomic, schema-stamped, with provenance), raw
# flight-data readers (delimited text, MATLAB .mat), channel maps, TOML config
# reading. Depends on core.
add_library(aeroid_io
  artifact_atomic.cc
  artifact_reader.cc
  artifact_writer.cc
  hdf5_support.cc
  maneuver_artifact.cc
  options_toml.cc
  output_check.cc
  provenance.cc
  # Raw flight-data readers, channel maps and the ingest checks.
  channel_map.cc
  delimited_reader.cc
  derived_air_data.cc
  maneuver_builder.cc
  manifest.cc
  map_channels.cc
  mat_reader.cc
  quality_checks.cc
  raw_table.cc
  resample.cc
  schema_check.cc
)
find_package(ZLIB REQUIRED)  # the .mat reader inflates compressed variables to check them
target_link_libraries(aeroid_io PUBLIC aeroid_core tomlplusplus::tomlplusplus
  PRIVATE hdf5::hdf5 PkgConfig::MATIO ZLIB::ZLIB)
