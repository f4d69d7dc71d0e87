aeroid_add_test(aeroid_estimation_test
  SOURCES noise_level_test.cc
  LIBS aeroid_estimation)
