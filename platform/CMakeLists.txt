# Platform: file formats, layout helpers, process facts, the pose pipeline around the runtime
# (pre -> session -> post, tracking, engine, C API) and the egopose CLI.
add_library(egp_platform STATIC npy_file.cc tensor_layout.cc process_stats.cc)
target_link_libraries(egp_platform PUBLIC egp_options egp_base)

# Frames and the one-pass crop/resize/convert/normalize into the network input.
add_library(egp_pre STATIC pre/frame.cc pre/preprocess.cc)
target_link_libraries(egp_pre PUBLIC egp_options egp_base)

# Its reference twin from stock OpenCV calls, and the CLI's pose pictures: workstation only,
# never the device library.
if(EGP_HAVE_OPENCV)
  add_library(egp_pre_opencv_ref STATIC pre/preprocess_ref_opencv.cc)
  target_link_libraries(egp_pre_opencv_ref PUBLIC egp_pre egp::opencv_imgproc)
endif()
if(TARGET egp::opencv_imgcodecs)
  add_library(egp_overlay STATIC overlay/pose_overlay.cc)
  target_link_libraries(egp_overlay PUBLIC egp_engine egp::opencv_imgcodecs)
endif()

# Anchors, camera/decoding parameters, box/pose/hand decoding and NMS.
add_library(egp_post STATIC post/anchors.cc post/camera.cc post/decoder.cc)
target_link_libraries(egp_post PUBLIC egp_options egp_base Eigen3::Eigen)

# The tracking crop and the One-Euro pose filter.
add_library(egp_tracking STATIC tracking/crop_tracker.cc tracking/one_euro_filter.cc)
target_link_libraries(egp_tracking PUBLIC egp_pre egp_post)

# PoseEngine (synchronous) and AsyncPoseEngine (latest-frame-wins worker).
add_library(egp_engine STATIC engine/pose_result.cc engine/pose_engine.cc engine/async_pose_engine.cc)
target_link_libraries(egp_engine PUBLIC egp_runtime egp_pre egp_post egp_tracking PRIVATE Threads::Threads)

# The C ABI (egopose.h): a static library for C/C++ callers in this build, and a shared one
# (libegopose.so / egopose.dll) for P/Invoke.
add_library(egp_capi STATIC capi/egopose_capi.cc capi/egopose_version.cc)
target_link_libraries(egp_capi PUBLIC egp_engine)
target_compile_definitions(egp_capi PUBLIC EGOPOSE_STATIC=1)
add_library(egopose_shared SHARED capi/egopose_capi.cc capi/egopose_version.cc)
target_link_libraries(egopose_shared PRIVATE egp_engine)
target_compile_definitions(egopose_shared PRIVATE EGOPOSE_BUILDING_DLL=1)
set_target_properties(egopose_shared PROPERTIES OUTPUT_NAME egopose CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)
# egopose_version() and egopose --version: the version, the commit at configure time (and, for
# the library, which XNNPACK is linked).
find_package(Git QUIET)
set(EGP_GIT_HASH unknown)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE git_hash OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_result)
  if(git_result EQUAL 0 AND git_hash)
    set(EGP_GIT_HASH ${git_hash})
  endif()
endif()
if(WIN32)
  # ARM64 links XNNPACK's AArch64 assembly (tools/build_windows_deps.sh); x86 XNNPACK has none.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
    set(EGP_XNNPACK_BUILD "XNNPACK ae108ef (source build, AArch64 assembly)")
  else()
    set(EGP_XNNPACK_BUILD "XNNPACK ae108ef (source build)")
  endif()
  # <build dir>/egopose.dll, not mingw's default platform/libegopose.dll.
  set_target_properties(egopose_shared PROPERTIES PREFIX "" RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
else()
  set(EGP_XNNPACK_BUILD "XNNPACK ae108ef (Debian libxnnpack0)")
endif()
set_source_files_properties(capi/egopose_version.cc PROPERTIES COMPILE_DEFINITIONS
  "EGP_VERSION_STRING=\"${PROJECT_VERSION}\";EGP_GIT_HASH=\"${EGP_GIT_HASH}\";EGP_XNNPACK_BUILD=\"${EGP_XNNPACK_BUILD}\"")
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" OR CMAKE_SYSTEM_NAME STREQUAL "Android")
  # Only the egopose_* entry points: nothing from the static libraries linked in, and no
  # libstdc++ symbols (tests/platform checks the export list).
  set(egp_exports_map ${CMAKE_CURRENT_SOURCE_DIR}/capi/egopose_exports.map)
  target_link_options(egopose_shared PRIVATE -Wl,--exclude-libs,ALL -Wl,--version-script=${egp_exports_map})
  set_target_properties(egopose_shared PROPERTIES LINK_DEPENDS ${egp_exports_map})
endif()

# The one argument parser of every egopose subcommand (convert's too, in the converter).
add_library(egp_cli_args STATIC cli/cli_args.cc)
target_link_libraries(egp_cli_args PUBLIC egp_options egp_base)

add_executable(egopose cli/main.cc cli/run_command.cc cli/network_input.cc cli/bench_command.cc cli/demo_command.cc
               cli/demo_sequence.cc cli/estimate_command.cc cli/overlay_output.cc cli/image_file_check.cc cli/engine_options.cc)
target_link_libraries(egopose PRIVATE egp_cli_args egp_platform egp_runtime egp_engine)
target_compile_definitions(egopose PRIVATE EGP_DEFAULT_MODEL_DIR="${EGP_MODELS_DIR}"
                           EGP_VERSION_STRING="${PROJECT_VERSION}" EGP_GIT_HASH="${EGP_GIT_HASH}")
if(TARGET egp_overlay)
  target_link_libraries(egopose PRIVATE egp_overlay)
  target_compile_definitions(egopose PRIVATE EGP_HAVE_OVERLAY=1)
endif()
if(EGP_BUILD_CONVERTER)
  target_link_libraries(egopose PRIVATE egp_converter)
  target_compile_definitions(egopose PRIVATE EGP_HAVE_CONVERTER=1)
endif()
# The CLI lands at <build dir>/egopose.
set_target_properties(egopose PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

include(package/package.cmake)
