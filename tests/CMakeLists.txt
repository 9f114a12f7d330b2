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
# have nothing to check there.
option(EGP_PYTHON_TESTS "Run the Python unit tests" ON)
if(EGP_PYTHON_TESTS AND NOT EGP_SANITIZE)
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
