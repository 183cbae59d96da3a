m3po_add_test(common_test
  SOURCES byte_io_test.cc csv_test.cc csv_log_test.cc file_io_test.cc file_lock_test.cc ini_test.cc number_format_test.cc seed_test.cc text_test.cc
  LIBS m3po_common m3po_test_support)
