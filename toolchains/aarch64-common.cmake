# What both ARM64 toolchain files share: where arm64 libraries are found, and how tests run.
if(NOT DEFINED EGP_ARM64_PREFIX)
  if(DEFINED ENV{EGP_ARM64_PREFIX})
    set(EGP_ARM64_PREFIX $ENV{EGP_ARM64_PREFIX})
  else()
    get_filename_component(EGP_ARM64_PREFIX ${CMAKE_CURRENT_LIST_DIR}/../build/arm64-prefix ABSOLUTE)
  endif()
endif()
set(EGP_ARM64_PREFIX ${EGP_ARM64_PREFIX} CACHE PATH "Unpacked arm64 XNNPACK/pthreadpool/cpuinfo")
# Multiarch arm64 packages (OpenCV, flatbuffers) live in /usr/lib/aarch64-linux-gnu; the prefix
# holds the ones that cannot be multiarch-installed.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH ${EGP_ARM64_PREFIX} ${EGP_ARM64_PREFIX}/usr /usr/aarch64-linux-gnu /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# Prefix libraries are found by RUNPATH at run time (they are not in the system's search path).
set(CMAKE_BUILD_RPATH ${EGP_ARM64_PREFIX}/usr/lib/aarch64-linux-gnu)
# Without -L: with multiarch libc6:arm64 installed, qemu's -L would mix two glibc versions and
# hang in pthread_create (env-notes §2c). EGP_QEMU_CPU picks the emulated CPU (e.g. cortex-a53).
set(EGP_QEMU_CPU "max" CACHE STRING "CPU model qemu-aarch64 emulates")
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-cpu;${EGP_QEMU_CPU})
