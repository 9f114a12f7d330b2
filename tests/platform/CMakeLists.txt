# The pose pipeline on the device: pre-processing, post-processing, tracking, engines, C API
# (the CLI on top of it: tests/apps).

# Pre (against the OpenCV twin), post (against the NumPy reference), tracking, the sync engine.
if(EGP_HAVE_OPENCV)
  egp_add_test_binary(egp_platform_tests NEEDS_REAL_MODEL pre_test.cc post_test.cc tracking_test.cc engine_test.cc
                      pose_test_graph.cc)
  target_link_libraries(egp_platform_tests PRIVATE egp_pre_opencv_ref egp_engine)
else()
  message(STATUS "egopose: pre_test.cc is not built (it compares against the OpenCV twin; no OpenCV here)")
  # post_test's NumPy comparisons start Debian's python3 from the test. Under wine a Windows
  # program can start a Linux one, but wine neither waits for it nor passes on its exit code, so
  # those cases cannot run there (the decoding is checked under wine against the seeded
  # network's reference outputs by the engine test).
  egp_add_test_binary(egp_platform_tests NEEDS_REAL_MODEL NOT_UNDER_WINE "^post: matches NumPy"
                      BECAUSE "they run Debian's python3, which wine starts without waiting for it or reading its exit code"
                      post_test.cc tracking_test.cc engine_test.cc pose_test_graph.cc)
  target_link_libraries(egp_platform_tests PRIVATE egp_engine)
endif()
# post_test runs the independent NumPy decoder (post_reference.py) with Debian's interpreter.
target_compile_definitions(egp_platform_tests PRIVATE EGP_PYTHON="${EGP_PYTHON}" EGP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The async engine on its own: the binary to build and run with -DEGP_SANITIZE=thread.
egp_add_test_binary(egp_async_engine_tests NEEDS_REAL_MODEL async_engine_test.cc pose_test_graph.cc)
target_link_libraries(egp_async_engine_tests PRIVATE egp_engine)

# No allocation per frame after warm-up; replaces the global operator new, so it is its own binary.
egp_add_test_binary(egp_platform_allocation_tests allocation_test.cc pose_test_graph.cc ../support/counting_allocator.cc)
target_link_libraries(egp_platform_allocation_tests PRIVATE egp_engine)

# The engines against absurd cameras, non-finite poses and a saturated async worker.
egp_add_test_binary(egp_engine_bad_input_tests engine_bad_input_test.cc pose_test_graph.cc)
target_link_libraries(egp_engine_bad_input_tests PRIVATE egp_engine)

# The C ABI's struct_size rules and bad values, from C++ (doctest) against the static library.
egp_add_test_binary(egp_capi_abi_tests capi_abi_test.cc pose_test_graph.cc)
target_link_libraries(egp_capi_abi_tests PRIVATE egp_capi)

# libegopose.so exports the egopose_* entry points and nothing else (no libstdc++ or XNNPACK
# symbols a host process could bind to by accident).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_NM)
  add_test(NAME libegopose_exports
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh ${CMAKE_NM} $<TARGET_FILE:egopose_shared> 20)
endif()

# Inputs for the C API and CLI tests (test network .egp, an NV12 frame, camera files), written
# at test time by a fixture into EGP_PLATFORM_INPUTS (tests/CMakeLists.txt; tests/apps reads them).
add_executable(egp_write_test_inputs write_test_inputs.cc pose_test_graph.cc ../support/egp_builder.cc)
target_link_libraries(egp_write_test_inputs PRIVATE egp_options egp_format)
add_test(NAME platform_test_inputs COMMAND egp_write_test_inputs ${EGP_PLATFORM_INPUTS})
set_tests_properties(platform_test_inputs PROPERTIES FIXTURES_SETUP platform_inputs)

# The C ABI from a C99 program that includes nothing but platform/egopose.h.
add_executable(egopose_capi_test capi_test.c)
set_target_properties(egopose_capi_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      LINKER_LANGUAGE CXX)
target_link_libraries(egopose_capi_test PRIVATE egp_capi m)
add_test(NAME capi_test COMMAND egopose_capi_test ${EGP_PLATFORM_INPUTS} ${EGP_REAL_MODEL})
set_tests_properties(capi_test PROPERTIES FIXTURES_REQUIRED "platform_inputs;real_model")
