aeroid_add_test(aeroid_workflow_test
  SOURCES run_workflow_test.cc workflow_file_test.cc freshness_test.cc workflow_test_support.cc
  LIBS aeroid_workflow)
