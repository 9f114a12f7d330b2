egp_add_test_binary(egp_runtime_tests memory_planner_test.cc model_load_test.cc session_test.cc load_gate_test.cc thread_count_test.cc thread_choice_test.cc read_file_test.cc
                    copy_op_test.cc)
target_link_libraries(egp_runtime_tests PRIVATE egp_runtime)

# Its own binary: it replaces the global operator new to count allocations.
egp_add_test_binary(egp_run_allocation_tests run_allocation_test.cc ../support/counting_allocator.cc)
target_link_libraries(egp_run_allocation_tests PRIVATE egp_runtime)

# The full network against PyTorch: every export matching GLOB in MODELS_DIR, converted once per
# run by the CONVERT_TEST fixture into build/CONVERTED_NAME, then run at 1 and 2 threads by
# PARITY_TEST (which expects at least EXPECTED converted models).
function(egp_network_parity convert_test parity_test converted_name models_dir glob expected)
  set(converted ${CMAKE_BINARY_DIR}/${converted_name})
  add_test(NAME ${convert_test}
           COMMAND bash -c "set -e; rm -rf '${converted}'; mkdir -p '${converted}'; \
for f in '${models_dir}'/${glob}; do \
  $<TARGET_FILE:egopose> convert \"$f\" -o '${converted}'/$(basename \"$f\" .onnx).egp >/dev/null; done; \
ls '${converted}' | grep -c egp")
  set_tests_properties(${convert_test} PROPERTIES FIXTURES_SETUP ${convert_test})
  add_test(NAME ${parity_test} COMMAND egp_network_parity_tests)
  set_tests_properties(${parity_test} PROPERTIES FIXTURES_REQUIRED ${convert_test}
                       ENVIRONMENT "EGP_MODELS_DIR=${models_dir};EGP_CONVERTED_DIR=${converted};EGP_EXPECTED_VARIANTS=${expected}")
endfunction()

if(EGP_BUILD_CONVERTER)
  add_executable(egp_network_parity_tests network_parity_test.cc)
  target_link_libraries(egp_network_parity_tests PRIVATE egp_test_support egp_runtime)
  # tools/export_test_models.py: opsets 9..17, BN kept, 384.
  egp_network_parity(convert_test_models network_parity converted_models ${EGP_MODELS_DIR} "egopose_op*.onnx" 13)
  # tools/export_equivalents.py: the same network with its heads written differently (most
  # through the general data-movement path); the count is `export_equivalents.py --list | wc -l`.
  egp_network_parity(convert_equivalent_models equivalent_exports_parity converted_equivalents
                   ${EGP_EQUIVALENT_MODELS_DIR} "equiv_*.onnx" 18)
endif()
