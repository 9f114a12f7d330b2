include(doctest)

# Shared by every C++ test binary: doctest main, seeded RNG, .egp builder, npy reader.
add_library(egp_test_support STATIC support/doctest_main.cc support/egp_builder.cc support/egp_reference_executor.cc
            support/tiny_graphs.cc support/session_run.cc)
target_link_libraries(egp_test_support PUBLIC egp_options egp_format egp_cli_support doctest::doctest)

# Where the exported models live (tools/export_test_models.py); tests that need one fail with a
# message naming the exporter when it is missing.
set(EGP_TEST_ENV "EGP_MODELS_DIR=${EGP_MODELS_DIR}")

# Tests left out of this build because they cannot mean anything here (no FIFOs on Windows, a
# Linux program started from a Windows one under wine, ...): each is written with its reason to
# tests_not_run.txt in the build folder, which tools/test.sh prints, so nothing is dropped silently.
# (Not where no test runs at all: EGP_TESTS_BUILD_ONLY, below.)
set(EGP_TESTS_NOT_RUN ${CMAKE_BINARY_DIR}/tests_not_run.txt)
file(WRITE ${EGP_TESTS_NOT_RUN} "")
function(egp_test_not_run what why)
  if(NOT EGP_TESTS_BUILD_ONLY)
    file(APPEND ${EGP_TESTS_NOT_RUN} "${what}: ${why}\n")
  endif()
endfunction()
# The Windows x64 build's tests run under wine (its CMAKE_CROSSCOMPILING_EMULATOR).
if(WIN32 AND CMAKE_CROSSCOMPILING_EMULATOR)
  set(EGP_UNDER_WINE ON)
else()
  set(EGP_UNDER_WINE OFF)
endif()

# Where nothing can run the test binaries (EGP_TESTS_BUILD_ONLY: Windows on ARM64) they are built
# and linked, but no doctest case is discovered (that would run them).
function(egp_discover_tests name)
  if(NOT EGP_TESTS_BUILD_ONLY)
    doctest_discover_tests(${name} ${ARGN})
  endif()
endfunction()

# The real (seeded) network as .egp for the engine, async-engine and C API tests: the fixture
# real_model converts the opset-9 export, with this build's converter or, in a cross build, with
# the build machine's egopose (EGP_HOST_EGOPOSE). Without either the fixture fails, and so do
# the tests that need it: they never skip.
set(EGP_HOST_EGOPOSE "" CACHE FILEPATH "egopose built for the build machine; converts exports in cross builds")
set(EGP_REAL_MODEL ${CMAKE_BINARY_DIR}/real_models/egopose_default.egp)
set(real_model_source ${EGP_MODELS_DIR}/egopose_op9_256.onnx)
if(EGP_BUILD_CONVERTER)
  add_test(NAME real_model COMMAND egopose convert ${real_model_source} -o ${EGP_REAL_MODEL})
elseif(EGP_HOST_EGOPOSE)
  add_test(NAME real_model COMMAND ${EGP_HOST_EGOPOSE} convert ${real_model_source} -o ${EGP_REAL_MODEL})
else()
  add_test(NAME real_model COMMAND ${CMAKE_COMMAND} -E false)
  message(WARNING "egopose: no converter and no EGP_HOST_EGOPOSE: the real-network tests will fail")
endif()
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/real_models)
set_tests_properties(real_model PROPERTIES FIXTURES_SETUP real_model)

# egp_add_test_binary(NAME [NEEDS_REAL_MODEL] [NOT_UNDER_WINE regex BECAUSE reason] SOURCES...):
# one doctest binary, a ctest entry per case. Under wine the entries whose case name matches the
# regex are DISABLED (ctest lists them as not run, and counts them neither way) once discovered,
# and named in tests_not_run.txt with the reason.
function(egp_add_test_binary name)
  cmake_parse_arguments(arg "NEEDS_REAL_MODEL" "NOT_UNDER_WINE;BECAUSE" "" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE egp_test_support)
  set(fixture "")
  if(arg_NEEDS_REAL_MODEL)
    # A compile definition, not ENVIRONMENT: doctest_discover_tests flattens a list of variables.
    target_compile_definitions(${name} PRIVATE EGP_REAL_MODEL="${EGP_REAL_MODEL}")
    set(fixture FIXTURES_REQUIRED real_model)
  endif()
  egp_discover_tests(${name} PROPERTIES ENVIRONMENT "${EGP_TEST_ENV}" ${fixture})
  if(arg_NOT_UNDER_WINE AND EGP_UNDER_WINE)
    # Included by ctest after the discovered list (doctest's include file came first).
    set(script ${CMAKE_CURRENT_BINARY_DIR}/${name}_not_under_wine.cmake)
    file(WRITE ${script} "foreach(t IN LISTS ${name}_TESTS)\n  if(t MATCHES \"${arg_NOT_UNDER_WINE}\")\n"
                         "    set_tests_properties(\"\${t}\" PROPERTIES DISABLED TRUE)\n  endif()\nendforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
    egp_test_not_run("${name}: the cases matching '${arg_NOT_UNDER_WINE}'" "${arg_BECAUSE}")
  endif()
endfunction()

# egp_add_cli_test(NAME n EXIT code MATCH regex [SECONDS s] [ENVIRONMENT k=v...] [FIXTURES f...]
#                  COMMAND <egopose arguments...>)
# Runs the egopose CLI (under the cross emulator, if any) and checks its exit code and that its
# output matches the regex (support/expect_exit.cmake): every CLI test checks both. SECONDS
# bounds the run (default 10) so a hang fails. The regex may not hold ';' (CMake would split it).
function(egp_add_cli_test)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;EXIT;MATCH;SECONDS" "ENVIRONMENT;FIXTURES;COMMAND")
  if(NOT arg_NAME OR "${arg_EXIT}" STREQUAL "" OR NOT arg_MATCH OR NOT arg_COMMAND)
    message(FATAL_ERROR "egp_add_cli_test needs NAME, EXIT, MATCH and COMMAND")
  endif()
  if(NOT arg_SECONDS)
    set(arg_SECONDS 10)
  endif()
  # Under wine a start alone can take seconds (the wineserver starting, beside the other ctest
  # job): the bound is there to catch hangs, so it is four times as long there.
  if(EGP_UNDER_WINE)
    math(EXPR arg_SECONDS "${arg_SECONDS} * 4")
  endif()
  add_test(NAME ${arg_NAME}
           COMMAND ${CMAKE_COMMAND} -DEXPECT_EXIT=${arg_EXIT} "-DEXPECT_MATCH=${arg_MATCH}" -DEXPECT_SECONDS=${arg_SECONDS}
                   -P ${PROJECT_SOURCE_DIR}/tests/support/expect_exit.cmake --
                   ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:egopose> ${arg_COMMAND})
  if(arg_FIXTURES)
    # PARSE_ARGV keeps a quoted "a;b" as one name, a fixture nobody sets up: the test would then
    # run before (or without) the files it reads. Fixtures are separate arguments.
    if(arg_FIXTURES MATCHES "\\\\;")
      message(FATAL_ERROR "egp_add_cli_test(${arg_NAME}): pass FIXTURES as separate arguments, not \"${arg_FIXTURES}\"")
    endif()
    set_tests_properties(${arg_NAME} PROPERTIES FIXTURES_REQUIRED "${arg_FIXTURES}")
  endif()
  if(arg_ENVIRONMENT)
    set_tests_properties(${arg_NAME} PROPERTIES ENVIRONMENT "${arg_ENVIRONMENT}")
  endif()
endfunction()

# Written by tests/platform's fixture (platform_inputs), read by tests/platform and tests/apps.
set(EGP_PLATFORM_INPUTS ${CMAKE_CURRENT_BINARY_DIR}/platform/inputs)
add_subdirectory(base)
add_subdirectory(runtime)
add_subdirectory(platform)
add_subdirectory(apps)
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

# The library as an app developer gets it: a device-style install (no tests, benchmarks,
# converter or OpenCV) consumed by a separate CMake project through find_package(egopose) and by
# pkg-config. Release flavour only: it builds the library a second time.
if(NOT EGP_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME consumer_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/consumer_package ${EGP_REAL_MODEL})
  set_tests_properties(consumer_package PROPERTIES FIXTURES_REQUIRED real_model TIMEOUT 1800)
endif()

# Structure-aware fuzzing of the loader (fuzz/model_structure_fuzz.cc): flatbuffer fields of small
# valid graphs changed through the schema (egp.bfbs, flatbuffers reflection), a bounded number of
# cases, a new seed each run (printed, with the command that replays it). Every flavour that runs
# its tests on the build machine; the cross builds have no reflection library to link.
if(NOT CMAKE_CROSSCOMPILING)
  set(EGP_SCHEMA_BINARY ${CMAKE_CURRENT_BINARY_DIR}/fuzz/egp.bfbs)
  add_custom_command(
    OUTPUT ${EGP_SCHEMA_BINARY}
    COMMAND ${EGP_FLATC} -b --schema -o ${CMAKE_CURRENT_BINARY_DIR}/fuzz ${PROJECT_SOURCE_DIR}/runtime/format/egp.fbs
    DEPENDS ${PROJECT_SOURCE_DIR}/runtime/format/egp.fbs
    COMMENT "flatc: egp.fbs as a binary schema")
  add_custom_target(egp_schema_binary ALL DEPENDS ${EGP_SCHEMA_BINARY})
  add_executable(egp_model_structure_fuzz fuzz/model_structure_fuzz.cc support/egp_builder.cc support/tiny_graphs.cc
                 support/egp_reference_executor.cc)
  target_link_libraries(egp_model_structure_fuzz PRIVATE egp_runtime flatbuffers::flatbuffers)
  add_dependencies(egp_model_structure_fuzz egp_schema_binary)
  # Sanitized cases are ~10x slower: the same minutes, fewer cases.
  if(EGP_SANITIZE)
    set(EGP_STRUCTURE_FUZZ_CASES 1500 CACHE STRING "Cases the structure-aware loader fuzzer runs in the suite")
  else()
    set(EGP_STRUCTURE_FUZZ_CASES 6000 CACHE STRING "Cases the structure-aware loader fuzzer runs in the suite")
  endif()
  add_test(NAME fuzz_model_structure COMMAND egp_model_structure_fuzz ${EGP_SCHEMA_BINARY} ${EGP_STRUCTURE_FUZZ_CASES})
  set_tests_properties(fuzz_model_structure PROPERTIES TIMEOUT 600)
endif()

# The loader fuzzer: clang's libFuzzer in the sanitizer flavour, run for a bounded time from
# seeds written by make_fuzz_seeds.
if(EGP_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(egp_make_fuzz_seeds fuzz/make_fuzz_seeds.cc support/egp_builder.cc support/tiny_graphs.cc)
  target_link_libraries(egp_make_fuzz_seeds PRIVATE egp_options egp_format)
  # Coverage feedback must come from the loader and the session, not only from the harness:
  # without it the fuzzer mutates blind (32 edges). The hooks cost the other tests little.
  target_compile_options(egp_runtime PRIVATE -fsanitize=fuzzer-no-link)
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
  set(parity_exports egopose_op13_256 egopose_op9_256)
  if(EGP_UNDER_WINE)
    # wine runs x64 code at native speed (about a second per export): every export, as on Linux.
    file(GLOB found RELATIVE ${EGP_MODELS_DIR} ${EGP_MODELS_DIR}/egopose_op*.onnx)
    list(TRANSFORM found REPLACE "\\.onnx$" "")
    list(REMOVE_ITEM found egopose_op13_256)
    list(APPEND parity_exports ${found})
    list(REMOVE_DUPLICATES parity_exports)
  endif()
  set(EGP_EMULATED_PARITY "${parity_exports}" CACHE STRING
      "Exports the emulated network parity runs with NEON kernels (the first also scalar and on cortex-a53)")
  set(EGP_A53_ENV "QEMU_CPU=cortex-a53")
  # Per output, of max|ref|: the seeded parity export in fp16 arithmetic under cortex-a76
  # (measured 8.2e-2 .. 2.3e-1: the stand-in weights amplify rounding ~100x).
  set(EGP_A76_FP16_PARITY_TOLERANCE 0.35)
  # The kernels the parity runs with: NEON on ARM64; on x64 (Windows under wine) the best the CPU has.
  set(EGP_PARITY_ISA_ENV "EGP_FORCE_ISA=neon")
  if(NOT CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(EGP_PARITY_ISA_ENV "EGP_FORCE_ISA=")
  endif()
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
                           ENVIRONMENT "${parity_env};${EGP_PARITY_ISA_ENV}")
    endforeach()
    add_test(NAME network_parity_scalar/${first} COMMAND egp_network_parity_tests --subcase=${first})
    set_tests_properties(network_parity_scalar/${first} PROPERTIES FIXTURES_REQUIRED converted_models
                         ENVIRONMENT "${parity_env};EGP_FORCE_ISA=scalar")
    if(CMAKE_SYSTEM_NAME STREQUAL "Linux")  # qemu-aarch64; the Windows flavour runs x64 under wine
      add_test(NAME cortex_a53/network_parity/${first} COMMAND egp_network_parity_tests --subcase=${first})
      set_tests_properties(cortex_a53/network_parity/${first} PROPERTIES FIXTURES_REQUIRED converted_models
                           ENVIRONMENT "${parity_env};${EGP_A53_ENV}" LABELS cortex_a53)
      # One export of the corpus of equivalent exports, whose translation head takes the general
      # data-movement path (an egp Copy), with the NEON kernels.
      option(EGP_EMULATED_EQUIVALENT_PARITY "Run one equivalent export's parity under the emulator" ON)
    endif()
    if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND EGP_EMULATED_EQUIVALENT_PARITY)
      set(EGP_EMULATED_EQUIVALENT "equiv_level_join_after_op13_256_sp" CACHE STRING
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
    endif()
  else()
    message(WARNING "egopose: EGP_HOST_EGOPOSE is not set, so the ARM64 build runs no network parity "
                    "(tools/build.sh arm64 sets it to the release build's egopose)")
  endif()
  # The kernels' ISA choice and every twin against its reference on the A53 (which also must
  # not pick the FP16 twins).
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    add_test(NAME cortex_a53/kernels COMMAND egp_kernel_tests "--test-case=isa:*,*every ISA*,f16: the table*")
    set_tests_properties(cortex_a53/kernels PROPERTIES ENVIRONMENT "${EGP_A53_ENV}" LABELS cortex_a53)
  endif()
  # fp16 arithmetic on the closest qemu model of HoloLens 2's Cortex-A75 (ARMv8.2-A with FP16
  # arithmetic, no SVE): the FP16 kernel twins against their references, the shipped trained
  # model in fp16 against itself in fp32, and the seeded parity exports converted with
  # --precision fp16 against PyTorch. The model also has the dot product the headset lacks; no
  # choice on the fp32/fp16 paths depends on it (bench/qemu/insn_bench.sh counts no SDOT/UDOT).
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(EGP_A76_ENV "QEMU_CPU=cortex-a76")
    add_test(NAME cortex_a76/kernels_f16 COMMAND egp_kernel_tests "--test-case=f16:*")
    set_tests_properties(cortex_a76/kernels_f16 PROPERTIES ENVIRONMENT "${EGP_A76_ENV}" LABELS cortex_a76)
    add_executable(egp_fp16_arithmetic_tests runtime/fp16_arithmetic_test.cc)
    target_link_libraries(egp_fp16_arithmetic_tests PRIVATE egp_test_support egp_runtime egp_cli_support)
    target_compile_definitions(egp_fp16_arithmetic_tests PRIVATE EGP_SHIPPED_MODEL="${PROJECT_SOURCE_DIR}/models/egopose_syndrill.egp")
    # Rendered frames of the shipped model's data, by the host's Python renderer.
    set(fp16_inputs ${CMAKE_BINARY_DIR}/fp16_rendered_inputs)
    add_test(NAME render_fp16_inputs
             COMMAND ${EGP_PYTHON} tools/syndrill/model_inputs.py --out ${fp16_inputs} --size 256
                     --categories centred,cut,none,far
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(render_fp16_inputs PROPERTIES FIXTURES_SETUP fp16_rendered_inputs)
    add_test(NAME cortex_a76/fp16_shipped_model COMMAND egp_fp16_arithmetic_tests)
    set_tests_properties(cortex_a76/fp16_shipped_model PROPERTIES ENVIRONMENT "EGP_FP16_INPUTS=${fp16_inputs};${EGP_A76_ENV}"
                         FIXTURES_REQUIRED fp16_rendered_inputs LABELS cortex_a76)
    if(EGP_HOST_EGOPOSE)
      set(fp16_dir ${CMAKE_BINARY_DIR}/converted_models_fp16)
      add_test(NAME convert_test_models_fp16
               COMMAND bash -c "set -e; rm -rf '${fp16_dir}'; mkdir -p '${fp16_dir}'; \
'${EGP_HOST_EGOPOSE}' convert '${EGP_MODELS_DIR}/${first}.onnx' --precision fp16 -o '${fp16_dir}/${first}.egp' >/dev/null")
      set_tests_properties(convert_test_models_fp16 PROPERTIES FIXTURES_SETUP converted_models_fp16)
      # The seeded stand-in weights amplify rounding ~100x (network_parity_fp16 in the host suite
      # needs 8e-2 for the weights' rounding alone): the bound catches a broken fp16 path (O(1)
      # errors), not the last digit; cortex_a76/fp16_shipped_model is the accuracy check.
      add_test(NAME cortex_a76/network_parity_fp16/${first} COMMAND egp_network_parity_tests --subcase=${first})
      set_tests_properties(cortex_a76/network_parity_fp16/${first} PROPERTIES FIXTURES_REQUIRED converted_models_fp16
                           ENVIRONMENT "EGP_MODELS_DIR=${EGP_MODELS_DIR};EGP_CONVERTED_DIR=${fp16_dir};EGP_EXPECTED_VARIANTS=1;EGP_PARITY_PRECISION=fp16;EGP_PARITY_TOLERANCE=${EGP_A76_FP16_PARITY_TOLERANCE};${EGP_A76_ENV}"
                           LABELS cortex_a76)
      # The emulated equivalent export (its translation head is an egp Copy) in fp16 arithmetic:
      # Copy over halves inside a whole network.
      if(EGP_EMULATED_EQUIVALENT_PARITY)
        set(equivalent_fp16_dir ${CMAKE_BINARY_DIR}/converted_equivalents_fp16)
        add_test(NAME convert_equivalent_models_fp16
                 COMMAND bash -c "set -e; rm -rf '${equivalent_fp16_dir}'; mkdir -p '${equivalent_fp16_dir}'; \
'${EGP_HOST_EGOPOSE}' convert '${EGP_EQUIVALENT_MODELS_DIR}/${EGP_EMULATED_EQUIVALENT}.onnx' --precision fp16 \
  -o '${equivalent_fp16_dir}/${EGP_EMULATED_EQUIVALENT}.egp' >/dev/null")
        set_tests_properties(convert_equivalent_models_fp16 PROPERTIES FIXTURES_SETUP converted_equivalents_fp16)
        add_test(NAME cortex_a76/equivalent_exports_parity_fp16/${EGP_EMULATED_EQUIVALENT} COMMAND egp_network_parity_tests)
        set_tests_properties(cortex_a76/equivalent_exports_parity_fp16/${EGP_EMULATED_EQUIVALENT} PROPERTIES
                             FIXTURES_REQUIRED converted_equivalents_fp16
                             ENVIRONMENT "EGP_MODELS_DIR=${EGP_EQUIVALENT_MODELS_DIR};EGP_CONVERTED_DIR=${equivalent_fp16_dir};EGP_EXPECTED_VARIANTS=1;EGP_PARITY_PRECISION=fp16;EGP_PARITY_TOLERANCE=${EGP_A76_FP16_PARITY_TOLERANCE};${EGP_A76_ENV}"
                             LABELS cortex_a76)
      endif()
    endif()
  endif()
endif()
if(WIN32)
  add_subdirectory(windows)
endif()

# The shipped trained model (models/egopose_syndrill.egp) detects the drill through the CLI on
# freshly rendered synthetic frames. Host builds only: it drives the host's Python renderer.
if(EGP_PYTHON_TESTS AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME syndrill_shipped_model
           COMMAND ${EGP_PYTHON} tests/syndrill/check_shipped_model.py --egopose $<TARGET_FILE:egopose>
                   --egp ${PROJECT_SOURCE_DIR}/models/egopose_syndrill.egp
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The script's exit code decides (non-zero on any failure or a missing model).
  # The demo on its own rendered sequence: the summary's counts agree with its frame lines, and
  # the tracking-on pass meets loose bounds (tests/syndrill/check_demo.py).
  add_test(NAME syndrill_demo_sequence
           COMMAND ${EGP_PYTHON} tests/syndrill/check_demo.py --egopose $<TARGET_FILE:egopose>
                   --egp ${PROJECT_SOURCE_DIR}/models/egopose_syndrill.egp
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The trainable network rebuilt from a converted .egp (tools/model/from_egp.py, how training
  # continues from the shipped model) against the PyTorch outputs of the seeded export.
  add_test(NAME from_egp_round_trip
           COMMAND ${EGP_PYTHON} tests/syndrill/check_from_egp.py --egopose $<TARGET_FILE:egopose>
                   --models ${EGP_MODELS_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
