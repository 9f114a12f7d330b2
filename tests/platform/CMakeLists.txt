# The pose pipeline on the device: pre-processing, post-processing, tracking, engines, C API, CLI.
# The lead adds this folder from tests/CMakeLists.txt with add_subdirectory(platform).

# Pre (against the OpenCV twin), post (against the NumPy reference), tracking, the sync engine.
if(EGP_HAVE_OPENCV)
  egp_add_test_binary(egp_platform_tests pre_test.cc post_test.cc tracking_test.cc engine_test.cc pose_test_graph.cc)
  target_link_libraries(egp_platform_tests PRIVATE egp_pre_opencv_ref egp_engine)
else()
  message(STATUS "egopose: pre_test.cc is not built (it compares against the OpenCV twin; no OpenCV here)")
  egp_add_test_binary(egp_platform_tests post_test.cc tracking_test.cc engine_test.cc pose_test_graph.cc)
  target_link_libraries(egp_platform_tests PRIVATE egp_engine)
endif()
# post_test runs the independent NumPy decoder (post_reference.py) with Debian's interpreter.
target_compile_definitions(egp_platform_tests PRIVATE EGP_PYTHON="${EGP_PYTHON}" EGP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The async engine on its own: the binary to build and run with -DEGP_SANITIZE=thread.
egp_add_test_binary(egp_async_engine_tests async_engine_test.cc pose_test_graph.cc)
target_link_libraries(egp_async_engine_tests PRIVATE egp_engine)

# No allocation per frame after warm-up; replaces the global operator new, so it is its own binary.
egp_add_test_binary(egp_platform_allocation_tests allocation_test.cc pose_test_graph.cc ../support/counting_allocator.cc)
target_link_libraries(egp_platform_allocation_tests PRIVATE egp_engine)

# Inputs for the C API and CLI tests (test network .egp, an NV12 frame, camera files), written
# at test time by a fixture.
add_executable(egp_write_test_inputs write_test_inputs.cc pose_test_graph.cc ../support/egp_builder.cc)
target_link_libraries(egp_write_test_inputs PRIVATE egp_options egp_format)
set(EGP_PLATFORM_INPUTS ${CMAKE_CURRENT_BINARY_DIR}/inputs)
add_test(NAME platform_test_inputs COMMAND egp_write_test_inputs ${EGP_PLATFORM_INPUTS})
set_tests_properties(platform_test_inputs PROPERTIES FIXTURES_SETUP platform_inputs)

# The C ABI from a C99 program that includes nothing but platform/egopose.h.
add_executable(egopose_capi_test capi_test.c)
set_target_properties(egopose_capi_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      LINKER_LANGUAGE CXX)
target_link_libraries(egopose_capi_test PRIVATE egp_capi m)
add_test(NAME capi_test COMMAND egopose_capi_test ${EGP_PLATFORM_INPUTS} ${EGP_MODELS_DIR}/egopose_default.egp)
set_tests_properties(capi_test PROPERTIES FIXTURES_REQUIRED platform_inputs)

# The CLI: egopose estimate on the test network and frame, and its errors. The command names the
# target, not $<TARGET_FILE:...>: only then does a cross build run it under the emulator.
set(EGP_EST egopose estimate ${EGP_PLATFORM_INPUTS}/pose_test_graph.egp
    --frame ${EGP_PLATFORM_INPUTS}/frame_896x504.nv12 --format nv12 --height 504)
add_test(NAME cli_estimate_json COMMAND ${EGP_EST} --width 896 --json
         --camera ${EGP_PLATFORM_INPUTS}/camera_params_hololens2.txt)
set_tests_properties(cli_estimate_json PROPERTIES FIXTURES_REQUIRED platform_inputs
  PASS_REGULAR_EXPRESSION "\"score\": [0-9.e-]+,.*\"rotation\": \\[.*\"translation\": \\[.*\"box\": \\[.*\"hand\": \\[\\[.*\"timing_ms\": {\"pre\": [0-9.e-]+, \"inference\": [0-9.e-]+, \"post\": [0-9.e-]+}")
add_test(NAME cli_estimate_text_original COMMAND ${EGP_EST} --width 896 --original)
set_tests_properties(cli_estimate_text_original PROPERTIES FIXTURES_REQUIRED platform_inputs
  PASS_REGULAR_EXPRESSION "crop +128 x 128 at \\(384, 188\\)")
add_test(NAME cli_estimate_wrong_size COMMAND ${EGP_EST} --width 640)
set_tests_properties(cli_estimate_wrong_size PROPERTIES FIXTURES_REQUIRED platform_inputs
  PASS_REGULAR_EXPRESSION "has 677376 bytes; a 640x504 nv12 frame has 483840")
add_test(NAME cli_estimate_odd_nv12 COMMAND ${EGP_EST} --width 895)
set_tests_properties(cli_estimate_odd_nv12 PROPERTIES FIXTURES_REQUIRED platform_inputs
  PASS_REGULAR_EXPRESSION "even width and height")
add_test(NAME cli_estimate_camera_missing COMMAND ${EGP_EST} --width 896
         --camera ${EGP_PLATFORM_INPUTS}/camera_params_missing.txt)
set_tests_properties(cli_estimate_camera_missing PROPERTIES FIXTURES_REQUIRED platform_inputs
  PASS_REGULAR_EXPRESSION "camera_params_missing.txt: 3 values; .* py is missing")
add_test(NAME cli_estimate_camera_nan COMMAND ${EGP_EST} --width 896
         --camera ${EGP_PLATFORM_INPUTS}/camera_params_nan.txt)
set_tests_properties(cli_estimate_camera_nan PROPERTIES FIXTURES_REQUIRED platform_inputs
  PASS_REGULAR_EXPRESSION "fy is not finite")
add_test(NAME cli_estimate_bad_model COMMAND egopose estimate
         ${EGP_PLATFORM_INPUTS}/pose_test_graph_short_head.egp --frame ${EGP_PLATFORM_INPUTS}/frame_896x504.nv12
         --format nv12 --width 896 --height 504)
set_tests_properties(cli_estimate_bad_model PROPERTIES FIXTURES_REQUIRED platform_inputs
  PASS_REGULAR_EXPRESSION "output 'regression' has shape \\(1,3060,4\\)")
