# AEROID_STATIC_LINK (top CMakeLists.txt): point the imported targets of the
# libraries Debian also ships as archives (HDF5 with szip/aec and zlib,
# matio, OpenSSL's libcrypto, pugixml, SQLite) at those archives, after their
# find_package calls. The archives are looked up here under names of their
# own, so a build folder configured before keeps working when the option
# changes. SQLite is switched by aeroid_static_sqlite3(), which the top
# CMakeLists.txt calls once pipeline/archive has found it (PkgConfig::SQLITE3,
# GLOBAL). An archive that is missing leaves that library shared, saying so.

# Points the imported target `target` at `archive` and sets its link interface.
function(_aeroid_use_archive target archive)
  set_target_properties(${target} PROPERTIES
    IMPORTED_LOCATION "${archive}"
    IMPORTED_LOCATION_RELEASE "${archive}"
    IMPORTED_LOCATION_DEBUG "${archive}"
    INTERFACE_LINK_LIBRARIES "${ARGN}")
endfunction()

function(aeroid_static_sqlite3)
  if(NOT AEROID_STATIC_LINK)
    return()
  endif()
  find_library(AEROID_SQLITE3_ARCHIVE NAMES libsqlite3.a)
  if(AEROID_SQLITE3_ARCHIVE)
    set_property(TARGET PkgConfig::SQLITE3 PROPERTY INTERFACE_LINK_LIBRARIES
                 "${AEROID_SQLITE3_ARCHIVE};m")
  else()
    message(WARNING "AEROID_STATIC_LINK: no libsqlite3.a; linking SQLite shared")
  endif()
endfunction()

if(NOT AEROID_STATIC_LINK)
  return()
endif()
find_package(ZLIB REQUIRED)

# HDF5: the serial archive and what it needs (szip through libaec, zlib). Its
# read-only S3 driver, for which the shared library loads curl, GnuTLS and
# Kerberos, is not linked: aeroid never selects it.
get_filename_component(_aeroid_hdf5_dir "${HDF5_C_LIBRARY_hdf5}" DIRECTORY)
find_library(AEROID_HDF5_ARCHIVE NAMES libhdf5_serial.a libhdf5.a
             HINTS "${_aeroid_hdf5_dir}" NO_DEFAULT_PATH)
find_library(AEROID_SZ_ARCHIVE NAMES libsz.a)
find_library(AEROID_AEC_ARCHIVE NAMES libaec.a)
find_library(AEROID_Z_ARCHIVE NAMES libz.a)
# matio goes with HDF5, both static or both shared: a shared matio beside a
# static HDF5 would load a second, shared HDF5 into the process.
find_library(AEROID_MATIO_ARCHIVE NAMES libmatio.a)
if(TARGET hdf5::hdf5 AND AEROID_HDF5_ARCHIVE AND AEROID_SZ_ARCHIVE AND AEROID_AEC_ARCHIVE
   AND AEROID_Z_ARCHIVE AND AEROID_MATIO_ARCHIVE)
  set(_aeroid_hdf5_archives "${AEROID_HDF5_ARCHIVE};${AEROID_SZ_ARCHIVE};${AEROID_AEC_ARCHIVE};${AEROID_Z_ARCHIVE}")
  _aeroid_use_archive(hdf5::hdf5 "${AEROID_HDF5_ARCHIVE}"
                      "${AEROID_SZ_ARCHIVE};${AEROID_AEC_ARCHIVE};${AEROID_Z_ARCHIVE};m;dl")
  # The HDF5 archives are named again after matio's: the linker reads an
  # archive once, in order, and io links HDF5 before matio.
  set_property(TARGET PkgConfig::MATIO PROPERTY INTERFACE_LINK_LIBRARIES
               "${AEROID_MATIO_ARCHIVE};${_aeroid_hdf5_archives};m")
else()
  message(WARNING "AEROID_STATIC_LINK: no static HDF5 with libsz.a, libaec.a, libz.a and "
                  "libmatio.a; linking HDF5 and matio shared")
endif()

# libcrypto (SHA-256 of the inputs for provenance).
get_filename_component(_aeroid_crypto_dir "${OPENSSL_CRYPTO_LIBRARY}" DIRECTORY)
find_library(AEROID_CRYPTO_ARCHIVE NAMES libcrypto.a HINTS "${_aeroid_crypto_dir}")
if(TARGET OpenSSL::Crypto AND AEROID_CRYPTO_ARCHIVE)
  _aeroid_use_archive(OpenSSL::Crypto "${AEROID_CRYPTO_ARCHIVE}" "dl;pthread")
else()
  message(WARNING "AEROID_STATIC_LINK: no libcrypto.a; linking OpenSSL shared")
endif()

# pugixml: its package has a static target beside the shared one.
if(TARGET pugixml::static)
  get_target_property(_aeroid_pugixml_a pugixml::static IMPORTED_LOCATION_NONE)
  if(_aeroid_pugixml_a AND EXISTS "${_aeroid_pugixml_a}")
    set_property(TARGET pugixml::pugixml PROPERTY INTERFACE_LINK_LIBRARIES pugixml::static)
  endif()
endif()
