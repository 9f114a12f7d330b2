# Cross-compiling for ARM64 Linux with Debian's gcc cross toolchain (g++-aarch64-linux-gnu).
# XNNPACK, pthreadpool and cpuinfo for arm64 cannot be multiarch-installed beside the amd64 ones,
# so tools/fetch_arm64_prefix.sh unpacks them into a prefix given by EGP_ARM64_PREFIX (default
# <source>/build/arm64-prefix); tools/setup_arm64.sh installs the rest. Tests run under
# qemu-aarch64 through CMAKE_CROSSCOMPILING_EMULATOR (aarch64-common.cmake).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# gcc-12 cross (12.2.0-14cross1) has an internal compiler error in the vectoriser at -O3
# (vect_transform_reduction, on a std::fmax reduction). A cache entry, because CMake appends its
# own -O3 to any *_INIT value.
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "")
# Only this compiler (not native gcc 12, not clang) reports -Wmismatched-new-delete on the tests
# that replace the global operator new/delete with malloc/free: a false positive after inlining.
set(CMAKE_CXX_FLAGS_INIT "-Wno-mismatched-new-delete")
include(${CMAKE_CURRENT_LIST_DIR}/aarch64-common.cmake)
