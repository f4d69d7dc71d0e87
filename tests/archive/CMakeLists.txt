aeroid_add_test(aeroid_archive_test
  SOURCES archive_test_model.cc increment_program_test.cc daveml_export_test.cc
          c_export_test.cc model_archive_test.cc
  LIBS aeroid_archive PkgConfig::SQLITE3)
