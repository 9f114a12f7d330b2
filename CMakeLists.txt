cmake_minimum_required(VERSION 3.25)
project(egopose VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EGP_WERROR "Treat warnings as errors" OFF)
option(EGP_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(EGP_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
set(EGP_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
set(EGP_PYTHON "/usr/bin/python3" CACHE FILEPATH "Debian interpreter with python3-torch and python3-onnx")
set(EGP_MODELS_DIR "${CMAKE_BINARY_DIR}/models" CACHE PATH
    "Where the exported test models live (tools/export_test_models.py writes them)")
set(EGP_EQUIVALENT_MODELS_DIR "${EGP_MODELS_DIR}_equivalent" CACHE PATH
    "The corpus of equivalent exports (tools/export_equivalents.py writes them)")

# The converter reads ONNX (libonnx + protobuf): a workstation tool, off for device builds.
if(CMAKE_CROSSCOMPILING)
  option(EGP_BUILD_CONVERTER "Build the ONNX converter" OFF)
else()
  option(EGP_BUILD_CONVERTER "Build the ONNX converter" ON)
endif()

# One place for warnings and sanitizers; every project target links egp_options.
add_library(egp_options INTERFACE)
target_compile_options(egp_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
if(EGP_WERROR)
  target_compile_options(egp_options INTERFACE -Werror)
endif()
if(EGP_SANITIZE)
  target_compile_options(egp_options INTERFACE -fsanitize=${EGP_SANITIZE} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(egp_options INTERFACE -fsanitize=${EGP_SANITIZE})
endif()
target_include_directories(egp_options INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})

include(toolchains/dependencies.cmake)

# egopose_version() and egopose --version name the commit at configure time.
find_package(Git QUIET)
set(EGP_GIT_HASH unknown)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE git_hash OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_result)
  if(git_result EQUAL 0 AND git_hash)
    set(EGP_GIT_HASH ${git_hash})
  endif()
endif()

add_subdirectory(base)
add_subdirectory(runtime)
add_subdirectory(kernels)
add_subdirectory(platform)
if(EGP_BUILD_CONVERTER)
  add_subdirectory(converter)
endif()
add_subdirectory(apps/egopose)
if(EGP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EGP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
