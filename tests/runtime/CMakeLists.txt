egp_add_test_binary(egp_runtime_tests memory_planner_test.cc model_load_test.cc session_test.cc load_gate_test.cc thread_count_test.cc read_file_test.cc)
target_link_libraries(egp_runtime_tests PRIVATE egp_runtime)

# Its own binary: it replaces the global operator new to count allocations.
egp_add_test_binary(egp_run_allocation_tests run_allocation_test.cc ../support/counting_allocator.cc)
target_link_libraries(egp_run_allocation_tests PRIVATE egp_runtime)

# The full network against PyTorch: every export in EGP_MODELS_DIR, converted once per run by
# the convert_test_models fixture.
if(EGP_BUILD_CONVERTER)
  set(EGP_CONVERTED_DIR ${CMAKE_BINARY_DIR}/converted_models)
  add_test(NAME convert_test_models
           COMMAND bash -c "set -e; rm -rf '${EGP_CONVERTED_DIR}'; mkdir -p '${EGP_CONVERTED_DIR}'; \
for f in '${EGP_MODELS_DIR}'/egopose_op*.onnx; do \
  $<TARGET_FILE:egopose> convert \"$f\" -o '${EGP_CONVERTED_DIR}'/$(basename \"$f\" .onnx).egp >/dev/null; done; \
ls '${EGP_CONVERTED_DIR}' | grep -c egp")
  set_tests_properties(convert_test_models PROPERTIES FIXTURES_SETUP converted_models)
  add_executable(egp_network_parity_tests network_parity_test.cc)
  target_link_libraries(egp_network_parity_tests PRIVATE egp_test_support egp_runtime)
  add_test(NAME network_parity COMMAND egp_network_parity_tests)
  set_tests_properties(network_parity PROPERTIES FIXTURES_REQUIRED converted_models
                       ENVIRONMENT "${EGP_TEST_ENV};EGP_CONVERTED_DIR=${EGP_CONVERTED_DIR}")
endif()
