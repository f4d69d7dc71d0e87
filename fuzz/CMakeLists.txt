# Fuzz targets of the readers (fuzz/README.md), one per input format:
#   AEROID_FUZZ=ON (clang): libFuzzer executables aeroid_fuzz_<name>, the whole
#     library built with -fsanitize=fuzzer-no-link,address,undefined (top
#     CMakeLists), run by tools/fuzz.sh;
#   otherwise, with the tests: aeroid_fuzz_replay_<name>, the same target with
#     a main() that feeds it every file of corpus/<name>/ (the seeds and the
#     inputs of past crashes), registered with ctest.
set(AEROID_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# Compiled once for all targets: the shared helpers, and the replay main().
add_library(aeroid_fuzz_support STATIC fuzz_support.cc)
target_include_directories(aeroid_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aeroid_fuzz_support PUBLIC aeroid_core)
if(NOT AEROID_FUZZ AND AEROID_BUILD_TESTS)
  add_library(aeroid_fuzz_replay_main STATIC replay_main.cc)
  target_link_libraries(aeroid_fuzz_replay_main PUBLIC aeroid_fuzz_support)
endif()

# aeroid_fuzz_target(name TestName libs...)
function(aeroid_fuzz_target name test_name)
  if(AEROID_FUZZ)
    add_executable(aeroid_fuzz_${name} ${name}_fuzzer.cc)
    target_link_libraries(aeroid_fuzz_${name} PRIVATE aeroid_fuzz_support ${ARGN})
    target_link_options(aeroid_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  elseif(AEROID_BUILD_TESTS)
    add_executable(aeroid_fuzz_replay_${name} ${name}_fuzzer.cc)
    target_link_libraries(aeroid_fuzz_replay_${name} PRIVATE aeroid_fuzz_replay_main ${ARGN})
    add_test(NAME FuzzCorpus.${test_name}
             COMMAND aeroid_fuzz_replay_${name} ${AEROID_FUZZ_CORPUS}/${name})
    # For the AEROID_SANITIZE build: libhdf5's own leaks on damaged files,
    # and its impossible allocation sizes failing as plain malloc fails.
    set_tests_properties(FuzzCorpus.${test_name} PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;ASAN_OPTIONS=allocator_may_return_null=1")
  endif()
endfunction()

aeroid_fuzz_target(delimited DelimitedReaderSurvivesEverySeedAndPastCrash aeroid_io)
aeroid_fuzz_target(mat MatReaderSurvivesEverySeedAndPastCrash aeroid_io PkgConfig::MATIO)
aeroid_fuzz_target(channel_map ChannelMapReaderSurvivesEverySeedAndPastCrash aeroid_io)
aeroid_fuzz_target(workflow WorkflowReaderSurvivesEverySeedAndPastCrash aeroid_workflow)
aeroid_fuzz_target(daveml DaveMlReaderSurvivesEverySeedAndPastCrash aeroid_model)
aeroid_fuzz_target(artifact ArtifactReaderSurvivesEverySeedAndPastCrash aeroid_io hdf5::hdf5)

# The binary seeds (corpus/mat, corpus/artifact), written by aeroid and matio.
if(NOT AEROID_FUZZ AND AEROID_BUILD_TESTS)
  add_executable(aeroid_fuzz_make_seeds make_seeds.cc)
  target_link_libraries(aeroid_fuzz_make_seeds PRIVATE aeroid_io PkgConfig::MATIO hdf5::hdf5)
endif()
