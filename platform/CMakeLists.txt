# Platform: the library that goes into an app, the pose pipeline around the runtime
# (pre -> session -> post, tracking, engine, C API). The egopose CLI is apps/egopose.

# Frames and the one-pass crop/resize/convert/normalize into the network input.
add_library(egp_pre STATIC pre/frame.cc pre/preprocess.cc)
target_link_libraries(egp_pre PUBLIC egp_options egp_base)

# Its reference twin from stock OpenCV calls: workstation only, never the device library.
if(EGP_HAVE_OPENCV)
  add_library(egp_pre_opencv_ref STATIC pre/preprocess_ref_opencv.cc)
  target_link_libraries(egp_pre_opencv_ref PUBLIC egp_pre egp::opencv_imgproc)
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
# egopose_version(): the version, the commit at configure time (EGP_GIT_HASH) and which XNNPACK
# is linked.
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

include(package/package.cmake)
