include(doctest)

# Shared by every C++ test binary: doctest main, seeded RNG, .egp builder, npy reader.
add_library(egp_test_support STATIC support/doctest_main.cc support/egp_builder.cc support/tiny_graphs.cc)
target_link_libraries(egp_test_support PUBLIC egp_options egp_format egp_platform doctest::doctest)

# Where the exported models live (tools/export_test_models.py); tests that need one fail with a
# message naming the exporter when it is missing.
set(EGP_TEST_ENV "EGP_MODELS_DIR=${EGP_MODELS_DIR}")

function(egp_add_test_binary name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE egp_test_support)
  doctest_discover_tests(${name} PROPERTIES ENVIRONMENT "${EGP_TEST_ENV}")
endfunction()

add_subdirectory(runtime)
add_subdirectory(platform)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kernels/CMakeLists.txt)
  add_subdirectory(kernels)
endif()
if(EGP_BUILD_CONVERTER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/converter/CMakeLists.txt)
  add_subdirectory(converter)
endif()

# The Python side (reference network, export, anchors): Release flavour only, the sanitizers
# have nothing to check there, and a cross build would only run the host's Python again.
option(EGP_PYTHON_TESTS "Run the Python unit tests" ON)
if(EGP_PYTHON_TESTS AND NOT EGP_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME python_unittests
           COMMAND ${EGP_PYTHON} -m unittest discover -s tests/python -t .
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The loader fuzzer: clang's libFuzzer in the sanitizer flavour, run for a bounded time from
# seeds written by make_fuzz_seeds.
if(EGP_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(egp_make_fuzz_seeds fuzz/make_fuzz_seeds.cc support/egp_builder.cc support/tiny_graphs.cc)
  target_link_libraries(egp_make_fuzz_seeds PRIVATE egp_options egp_format)
  add_executable(egp_model_load_fuzz fuzz/model_load_fuzz.cc)
  target_compile_options(egp_model_load_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(egp_model_load_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(egp_model_load_fuzz PRIVATE egp_runtime)
  set(EGP_FUZZ_SECONDS 60 CACHE STRING "How long CI fuzzes the loader")
  add_test(NAME fuzz_model_load
           COMMAND ${CMAKE_COMMAND} -E env bash -c
             "rm -rf corpus && mkdir -p corpus && ./egp_make_fuzz_seeds corpus && ./egp_model_load_fuzz -max_total_time=${EGP_FUZZ_SECONDS} -max_len=4096 -timeout=10 -rss_limit_mb=3000 corpus"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# The ARM64 build under qemu-aarch64 (CMAKE_CROSSCOMPILING_EMULATOR). It has no converter (that
# needs libonnx), so the full-network parity runs on .egp files converted by a host build's
# egopose (EGP_HOST_EGOPOSE; tools/build.sh arm64 points it at build/release). An emulated
# inference takes ~10 s, so only a few exports run: with the NEON kernels, with the scalar
# fallback, and on a Cortex-A53 (ARMv8.0: no fp16 arithmetic, no dot-product), where run-time
# detection must keep every instruction legal. qemu reads QEMU_CPU from the environment.
if(CMAKE_CROSSCOMPILING AND NOT EGP_BUILD_CONVERTER)
  set(EGP_HOST_EGOPOSE "" CACHE FILEPATH "egopose built for the build machine; converts the parity exports")
  set(EGP_EMULATED_PARITY "egopose_op13_256;egopose_op9_256" CACHE STRING
      "Exports the emulated network parity runs with NEON kernels (the first also scalar and on cortex-a53)")
  set(EGP_A53_ENV "QEMU_CPU=cortex-a53")
  if(EGP_HOST_EGOPOSE)
    add_executable(egp_network_parity_tests runtime/network_parity_test.cc)
    target_link_libraries(egp_network_parity_tests PRIVATE egp_test_support egp_runtime)
    # Every export is converted (~0.6 s each on the host) because the test checks it sees all of
    # them; --subcase picks the ones that run.
    set(EGP_CONVERTED_DIR ${CMAKE_BINARY_DIR}/converted_models)
    add_test(NAME convert_test_models
             COMMAND bash -c "set -e; rm -rf '${EGP_CONVERTED_DIR}'; mkdir -p '${EGP_CONVERTED_DIR}'; \
for f in '${EGP_MODELS_DIR}'/egopose_op*.onnx; do \
  '${EGP_HOST_EGOPOSE}' convert \"$f\" -o '${EGP_CONVERTED_DIR}'/$(basename \"$f\" .onnx).egp >/dev/null; done; \
ls '${EGP_CONVERTED_DIR}' | grep -c egp")
    set_tests_properties(convert_test_models PROPERTIES FIXTURES_SETUP converted_models)
    set(parity_env "${EGP_TEST_ENV};EGP_CONVERTED_DIR=${EGP_CONVERTED_DIR}")
    list(GET EGP_EMULATED_PARITY 0 first)
    foreach(variant IN LISTS EGP_EMULATED_PARITY)
      add_test(NAME network_parity/${variant} COMMAND egp_network_parity_tests --subcase=${variant})
      set_tests_properties(network_parity/${variant} PROPERTIES FIXTURES_REQUIRED converted_models
                           ENVIRONMENT "${parity_env};EGP_FORCE_ISA=neon")
    endforeach()
    add_test(NAME network_parity_scalar/${first} COMMAND egp_network_parity_tests --subcase=${first})
    set_tests_properties(network_parity_scalar/${first} PROPERTIES FIXTURES_REQUIRED converted_models
                         ENVIRONMENT "${parity_env};EGP_FORCE_ISA=scalar")
    add_test(NAME cortex_a53/network_parity/${first} COMMAND egp_network_parity_tests --subcase=${first})
    set_tests_properties(cortex_a53/network_parity/${first} PROPERTIES FIXTURES_REQUIRED converted_models
                         ENVIRONMENT "${parity_env};${EGP_A53_ENV}" LABELS cortex_a53)
    # One export of the corpus of equivalent exports, whose translation head takes the general
    # data-movement path (an egp Copy), with the NEON kernels.
    set(EGP_EMULATED_EQUIVALENT "equiv_level_join_after_op13_256" CACHE STRING
        "The equivalent export (tools/export_equivalents.py) the emulated parity runs")
    set(equivalent_dir ${CMAKE_BINARY_DIR}/converted_equivalents)
    add_test(NAME convert_equivalent_models
             COMMAND bash -c "set -e; rm -rf '${equivalent_dir}'; mkdir -p '${equivalent_dir}'; \
'${EGP_HOST_EGOPOSE}' convert '${EGP_EQUIVALENT_MODELS_DIR}/${EGP_EMULATED_EQUIVALENT}.onnx' \
  -o '${equivalent_dir}/${EGP_EMULATED_EQUIVALENT}.egp' >/dev/null")
    set_tests_properties(convert_equivalent_models PROPERTIES FIXTURES_SETUP converted_equivalents)
    add_test(NAME equivalent_exports_parity/${EGP_EMULATED_EQUIVALENT} COMMAND egp_network_parity_tests)
    set_tests_properties(equivalent_exports_parity/${EGP_EMULATED_EQUIVALENT} PROPERTIES
                         FIXTURES_REQUIRED converted_equivalents
                         ENVIRONMENT "EGP_MODELS_DIR=${EGP_EQUIVALENT_MODELS_DIR};EGP_CONVERTED_DIR=${equivalent_dir};EGP_EXPECTED_VARIANTS=1;EGP_FORCE_ISA=neon")
  else()
    message(WARNING "egopose: EGP_HOST_EGOPOSE is not set, so the ARM64 build runs no network parity "
                    "(tools/build.sh arm64 sets it to the release build's egopose)")
  endif()
  # The kernels' ISA choice and every twin against its reference on the A53.
  add_test(NAME cortex_a53/kernels COMMAND egp_kernel_tests "--test-case=isa:*,*every ISA*")
  set_tests_properties(cortex_a53/kernels PROPERTIES ENVIRONMENT "${EGP_A53_ENV}" LABELS cortex_a53)
endif()
