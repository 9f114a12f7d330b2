# What both ARM64 toolchain files share: where arm64 libraries are found, and how tests run.
if(NOT DEFINED EGP_ARM64_PREFIX)
  if(DEFINED ENV{EGP_ARM64_PREFIX})
    set(EGP_ARM64_PREFIX $ENV{EGP_ARM64_PREFIX})
  else()
    get_filename_component(EGP_ARM64_PREFIX ${CMAKE_CURRENT_LIST_DIR}/../build/arm64-prefix ABSOLUTE)
  endif()
endif()
set(EGP_ARM64_PREFIX ${EGP_ARM64_PREFIX} CACHE PATH "Unpacked arm64 XNNPACK/pthreadpool/cpuinfo")
if(NOT EXISTS ${EGP_ARM64_PREFIX}/usr/include/xnnpack.h)
  message(FATAL_ERROR "egopose: no arm64 XNNPACK in EGP_ARM64_PREFIX=${EGP_ARM64_PREFIX}; "
                      "run tools/setup_arm64.sh (or tools/fetch_arm64_prefix.sh PREFIX)")
endif()
# Multiarch arm64 packages (OpenCV, flatbuffers, cpuinfo0) live in /usr/lib/aarch64-linux-gnu;
# the prefix holds the ones that cannot be multiarch-installed. Headers that are the same on
# every architecture (Eigen, doctest, OpenCV's) come from /usr/include.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH ${EGP_ARM64_PREFIX} ${EGP_ARM64_PREFIX}/usr /usr/aarch64-linux-gnu /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# Prefix libraries are found by RUNPATH at run time (they are not in the system's search path).
# RUNPATH only serves a binary's direct dependencies, so dependencies.cmake links pthreadpool and
# cpuinfo explicitly beside XNNPACK.
set(CMAKE_BUILD_RPATH ${EGP_ARM64_PREFIX}/usr/lib/aarch64-linux-gnu)

# Tests run under qemu-aarch64 (binfmt_misc is usually not mounted, so an arm64 binary cannot be
# started directly). With multiarch libc6:arm64 installed, the guest uses its loader
# /lib/ld-linux-aarch64.so.1 and no -L: -L /usr/aarch64-linux-gnu would pair the cross
# toolchain's loader with the multiarch libc and hang in pthread_create. Without multiarch, -L is
# what finds the cross toolchain's libc.
if(EXISTS /lib/ld-linux-aarch64.so.1)
  set(EGP_QEMU_COMMAND qemu-aarch64)
else()
  set(EGP_QEMU_COMMAND qemu-aarch64 -L /usr/aarch64-linux-gnu)
endif()
# The emulated CPU: empty means qemu's default (max: ARMv8.x with fp16 arithmetic, dot-product,
# SVE) unless the environment's QEMU_CPU names one, which is how single tests (and whole ctest
# runs: QEMU_CPU=cortex-a53 ctest) pick another CPU without reconfiguring. A value here wins.
set(EGP_QEMU_CPU "" CACHE STRING "CPU model qemu-aarch64 emulates (empty: QEMU_CPU or max)")
if(EGP_QEMU_CPU)
  list(APPEND EGP_QEMU_COMMAND -cpu ${EGP_QEMU_CPU})
endif()
set(CMAKE_CROSSCOMPILING_EMULATOR ${EGP_QEMU_COMMAND})
