find_package(ZLIB REQUIRED)  # reader_fuzz_findings_test.cc writes compressed .mat elements
aeroid_add_test(aeroid_io_test
  SOURCES options_toml_test.cc provenance_test.cc
  LIBS aeroid_io)
aeroid_add_test(aeroid_artifact_test
  SOURCES artifact_test.cc artifact_read_errors_test.cc artifact_kill_test.cc
    artifact_foreign_test.cc maneuver_artifact_test.cc schema_check_test.cc
    reader_fuzz_findings_test.cc
  LIBS aeroid_io hdf5::hdf5 ZLIB::ZLIB)
aeroid_add_test(aeroid_ingest_io_test
  SOURCES delimited_reader_test.cc mat_reader_test.cc channel_map_test.cc derived_channels_test.cc
    quality_checks_test.cc resample_test.cc manifest_test.cc real_flight_data_test.cc
  LIBS aeroid_io PkgConfig::MATIO)
