aeroid_add_test(aeroid_ingest_stage_test
  SOURCES ingest_test.cc ingest_real_data_test.cc
  LIBS aeroid_stages)
aeroid_add_test(aeroid_kinematic_stage_test
  SOURCES kinematic_test.cc kinematic_real_data_test.cc kinematic_delays_from_model_test.cc
  LIBS aeroid_stages aeroid_test_simulate)
aeroid_add_test(aeroid_estimate_stage_test
  SOURCES estimate_test.cc textbook_cases_test.cc
  LIBS aeroid_stages aeroid_test_simulate)
aeroid_add_test(aeroid_structure_stage_test
  SOURCES structure_test.cc
  LIBS aeroid_stages aeroid_test_simulate)
aeroid_add_test(aeroid_simulate_test
  SOURCES simulate_test.cc synthetic_air_data_test.cc
  LIBS aeroid_stages)
aeroid_add_test(aeroid_model_trim_test
  SOURCES model_trim_test.cc
  LIBS aeroid_stages)
aeroid_add_test(aeroid_new_aircraft_test
  SOURCES new_aircraft_test.cc
  LIBS aeroid_stages)
aeroid_add_test(aeroid_validate_stage_test
  SOURCES validate_test.cc validate_departures_test.cc
  LIBS aeroid_stages aeroid_test_simulate)
aeroid_add_test(aeroid_reproducible_test
  SOURCES reproducible_test.cc
  LIBS aeroid_stages)
aeroid_add_test(aeroid_stage_faults_test
  SOURCES stage_faults_test.cc
  LIBS aeroid_stages aeroid_test_simulate)
aeroid_add_test(aeroid_ablation_test
  SOURCES ablation_test.cc
  LIBS aeroid_stages aeroid_test_simulate)
aeroid_add_test(aeroid_truth_recovery_test
  SOURCES truth_recovery_test.cc
  LIBS aeroid_stages aeroid_test_simulate)
aeroid_add_test(aeroid_truth_grading_test
  SOURCES truth_grading_test.cc
  LIBS aeroid_stages aeroid_test_simulate)
