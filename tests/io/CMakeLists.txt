aeroid_add_test(aeroid_io_test
  SOURCES options_toml_test.cc
  LIBS aeroid_io)
