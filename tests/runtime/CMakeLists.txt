egp_add_test_binary(egp_runtime_tests memory_planner_test.cc model_load_test.cc loader_proofs_test.cc session_test.cc load_gate_test.cc thread_count_test.cc thread_choice_test.cc
                    mapped_file_test.cc half_weights_test.cc depthwise_multiplier_test.cc
                    copy_op_test.cc global_average_pool_test.cc writer_aware_planner_test.cc op_schedule_test.cc)
target_link_libraries(egp_runtime_tests PRIVATE egp_runtime)

# Its own binary: it replaces the global operator new to count allocations.
egp_add_test_binary(egp_run_allocation_tests run_allocation_test.cc ../support/counting_allocator.cc)
target_link_libraries(egp_run_allocation_tests PRIVATE egp_runtime)

# The full network against PyTorch: every export matching GLOB in MODELS_DIR, converted once per
# run by the CONVERT_TEST fixture into build/CONVERTED_NAME (with `egopose convert PRECISION`),
# then run at 1 and 2 threads by PARITY_TEST (which expects at least EXPECTED converted models).
# fp16 files are held to TOLERANCE x max|ref| per output (network_parity_test.cc).
function(egp_network_parity convert_test parity_test converted_name models_dir glob expected)
  cmake_parse_arguments(arg "" "PRECISION;TOLERANCE" "" ${ARGN})
  if(NOT arg_PRECISION)
    set(arg_PRECISION fp32)
  endif()
  set(converted ${CMAKE_BINARY_DIR}/${converted_name})
  add_test(NAME ${convert_test}
           COMMAND bash -c "set -e; rm -rf '${converted}'; mkdir -p '${converted}'; \
for f in '${models_dir}'/${glob}; do \
  $<TARGET_FILE:egopose> convert \"$f\" --precision ${arg_PRECISION} -o '${converted}'/$(basename \"$f\" .onnx).egp >/dev/null; done; \
ls '${converted}' | grep -c egp")
  set_tests_properties(${convert_test} PROPERTIES FIXTURES_SETUP ${convert_test})
  add_test(NAME ${parity_test} COMMAND egp_network_parity_tests)
  set(env "EGP_MODELS_DIR=${models_dir};EGP_CONVERTED_DIR=${converted};EGP_EXPECTED_VARIANTS=${expected}")
  if(arg_TOLERANCE)
    list(APPEND env "EGP_PARITY_TOLERANCE=${arg_TOLERANCE}")
  endif()
  set_tests_properties(${parity_test} PROPERTIES FIXTURES_REQUIRED ${convert_test} ENVIRONMENT "${env}")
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
  # The same two corpora with fp16 weights (widened to fp32 on this CPU), against the same fp32
  # PyTorch references. The seeded stand-in weights amplify the 2^-12 relative rounding of the
  # weights about 100x: measured 1.9e-2..5.7e-2 of max|ref| per output (rms 1.6e-2..2.3e-2), all
  # of it from the rounding (fp32 arithmetic); a trained checkpoint of the same network stays
  # within 1.1e-3. The bound catches a wrong storage or widening (those give O(1) errors); the
  # exactness of the widening is half_weights_test.cc's.
  egp_network_parity(convert_test_models_fp16 network_parity_fp16 converted_models_fp16 ${EGP_MODELS_DIR}
                     "egopose_op*.onnx" 13 PRECISION fp16 TOLERANCE 8e-2)
  egp_network_parity(convert_equivalent_models_fp16 equivalent_exports_parity_fp16 converted_equivalents_fp16
                     ${EGP_EQUIVALENT_MODELS_DIR} "equiv_*.onnx" 18 PRECISION fp16 TOLERANCE 8e-2)
endif()

# The real network's 2-thread schedule and arena plan (op_schedule.h, writer_aware_planner.h).
egp_add_test_binary(egp_thread_plan_tests NEEDS_REAL_MODEL thread_plan_test.cc)
target_link_libraries(egp_thread_plan_tests PRIVATE egp_runtime)
