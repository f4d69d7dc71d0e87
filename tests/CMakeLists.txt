# The GoogleTest suite. One executable per library area; every TEST is
# registered with ctest by gtest_discover_tests. Tests reading real data from
# ../shared skip with a message when it is absent.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(aeroid_test_support STATIC support/test_support.cc)
target_include_directories(aeroid_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(aeroid_test_support PUBLIC aeroid_core GTest::gtest)
target_compile_definitions(aeroid_test_support PRIVATE
  AEROID_SHARED_DIR_DEFAULT="${AEROID_SHARED_DIR}"
  AEROID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Synthetic archives from `aeroid simulate` for the tests of every layer (a
# test may depend on a higher layer than the code it tests; the libraries
# keep core -> io -> model -> estimation -> stages).
add_library(aeroid_test_simulate STATIC support/simulated_archive.cc)
target_link_libraries(aeroid_test_simulate PUBLIC aeroid_test_support aeroid_stages)

# aeroid_add_test(NAME sources... LIBS libs...)
function(aeroid_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE aeroid_test_support ${ARG_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "AEROID_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(model)
add_subdirectory(estimation)
add_subdirectory(stages)
add_subdirectory(archive)
add_subdirectory(workflow)
