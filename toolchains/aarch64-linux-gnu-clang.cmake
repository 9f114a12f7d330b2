# Cross-compiling for ARM64 Linux with clang 14 (Debian's clang and lld), reusing the gcc cross
# toolchain's libstdc++ and crt files (g++-aarch64-linux-gnu must be installed). It has no -O3
# problem, so Release stays -O3 like the host build. See aarch64-linux-gnu.cmake for the prefix
# and aarch64-common.cmake for the emulator.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER clang)
set(CMAKE_CXX_COMPILER clang++)
set(CMAKE_C_COMPILER_TARGET aarch64-linux-gnu)
set(CMAKE_CXX_COMPILER_TARGET aarch64-linux-gnu)
set(CMAKE_EXE_LINKER_FLAGS_INIT "-fuse-ld=lld")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-fuse-ld=lld")
set(CMAKE_MODULE_LINKER_FLAGS_INIT "-fuse-ld=lld")
include(${CMAKE_CURRENT_LIST_DIR}/aarch64-common.cmake)
