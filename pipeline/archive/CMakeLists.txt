# Layer 5, archive: the model archive (SQLite index of every fitted model
# version, immutable copies) and the exports to DAVE-ML and C. Depends on
# core, io, model and estimation; stages and the commands use it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET GLOBAL sqlite3)
add_library(aeroid_archive
  program.cc
  increment_program.cc
  daveml_export.cc
  daveml_total.cc
  c_export.cc
  model_archive.cc
  model_version.cc
  model_export.cc
  registration.cc
)
target_link_libraries(aeroid_archive PUBLIC aeroid_estimation aeroid_model aeroid_io aeroid_core
                      PRIVATE PkgConfig::SQLITE3 pugixml::pugixml)
