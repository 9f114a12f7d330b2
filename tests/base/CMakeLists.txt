# The base layer (base/): file reading.
egp_add_test_binary(egp_base_tests read_file_test.cc)
target_link_libraries(egp_base_tests PRIVATE egp_base)
