aeroid_add_test(aeroid_model_test
  SOURCES frames_test.cc
  LIBS aeroid_model)
