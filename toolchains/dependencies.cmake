# Finds the Debian 12 packages the build uses and wraps each in an imported target.
# XNNPACK, pthreadpool and cpuinfo ship no usable CMake config (Debian's cpuinfo config points at
# a libclog.a path that does not exist and aborts configure even with QUIET), and OpenCV's config lives only in the huge libopencv-dev,
# so those are found by path. A cross build adds its arm64 prefix through CMAKE_FIND_ROOT_PATH.

if(WIN32)
  include(${CMAKE_CURRENT_LIST_DIR}/windows-dependencies.cmake)
  return()
endif()

function(egp_find_library target header lib_name)
  find_path(${target}_INCLUDE_DIR ${header} PATH_SUFFIXES ${ARGN})
  find_library(${target}_LIBRARY ${lib_name})
  if(NOT ${target}_INCLUDE_DIR OR NOT ${target}_LIBRARY)
    message(FATAL_ERROR "egopose: ${lib_name} not found (header ${header}). "
                        "Run tools/setup.sh, which installs the Debian packages.")
  endif()
  add_library(egp::${target} UNKNOWN IMPORTED)
  set_target_properties(egp::${target} PROPERTIES
    IMPORTED_LOCATION "${${target}_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${${target}_INCLUDE_DIR}")
endfunction()

egp_find_library(pthreadpool pthreadpool.h pthreadpool)
egp_find_library(cpuinfo cpuinfo.h cpuinfo)
egp_find_library(xnnpack xnnpack.h XNNPACK)
# xnnpack.h includes pthreadpool.h; libXNNPACK needs both at link time.
set_property(TARGET egp::xnnpack APPEND PROPERTY INTERFACE_LINK_LIBRARIES egp::pthreadpool egp::cpuinfo)

# OpenCV is for the tests and benchmarks (the pre-processing's reference twin) and the
# workstation CLI's pictures (overlays, PNG/JPEG frames): the device library never needs it.
# CMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON keeps it out on purpose.
set(EGP_HAVE_OPENCV OFF)
if((EGP_BUILD_TESTS OR EGP_BUILD_BENCH OR EGP_BUILD_CONVERTER) AND NOT CMAKE_DISABLE_FIND_PACKAGE_OpenCV)
  set(EGP_HAVE_OPENCV ON)
  egp_find_library(opencv_core opencv2/core.hpp opencv_core opencv4)
  egp_find_library(opencv_imgproc opencv2/imgproc.hpp opencv_imgproc opencv4)
  set_property(TARGET egp::opencv_imgproc APPEND PROPERTY INTERFACE_LINK_LIBRARIES egp::opencv_core)
  # imgcodecs (PNG/JPEG for the CLI's overlays and picture frames) drags in dozens of image
  # libraries; setup_arm64.sh does not install its arm64 build, so a cross build goes without
  # the pictures (the CLI says so when asked for one) and the host build tests them.
  # (Multiarch headers are shared, so the target's library decides; egp_find_library reuses the
  # cached result.)
  if(CMAKE_CROSSCOMPILING)
    find_library(opencv_imgcodecs_LIBRARY opencv_imgcodecs)
  endif()
  if(NOT CMAKE_CROSSCOMPILING OR opencv_imgcodecs_LIBRARY)
    egp_find_library(opencv_imgcodecs opencv2/imgcodecs.hpp opencv_imgcodecs opencv4)
    set_property(TARGET egp::opencv_imgcodecs APPEND PROPERTY INTERFACE_LINK_LIBRARIES egp::opencv_imgproc)
  else()
    message(STATUS "egopose: no opencv_imgcodecs for the target: the CLI is built without overlays and picture frames")
  endif()
elseif(EGP_BUILD_TESTS OR EGP_BUILD_BENCH)
  message(FATAL_ERROR "egopose: the tests and benchmarks need OpenCV (its pre-processing is their reference); "
                      "configure with -DEGP_BUILD_TESTS=OFF -DEGP_BUILD_BENCH=OFF for a build without it")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(FlatBuffers CONFIG REQUIRED)
find_package(Threads REQUIRED)

# flatc runs on the build machine, also when cross-compiling.
find_program(EGP_FLATC flatc REQUIRED)

if(EGP_BUILD_TESTS)
  find_package(doctest CONFIG REQUIRED)
endif()
if(EGP_BUILD_CONVERTER)
  find_package(ONNX CONFIG REQUIRED)
  find_package(Protobuf REQUIRED)
endif()
