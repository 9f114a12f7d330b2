#!/usr/bin/env bash
# Configures and builds one flavour into build/<flavour>: release (default), asan
# (AddressSanitizer + UndefinedBehaviorSanitizer, built with clang), or arm64 (cross-compiled
# with clang, tests under qemu-aarch64; arm64-gcc: the same with the gcc cross compiler). The
# arm64 flavours need tools/setup_arm64.sh, and the release build's egopose to convert the
# parity models (the converter is not cross-built; EGP_HOST_EGOPOSE names another one).
# windows-arm64 and windows-x64 cross-compile egopose.dll, the CLI and the tests with Zig
# (tools/setup_windows.sh, run from here); the x64 tests run under wine64. windows-arm64-uwp
# builds only egopose.dll, as for a UWP app container.
set -euo pipefail
cd "$(dirname "$0")/.."
flavour=${1:-release}
jobs=${EGP_JOBS:-$(nproc)}
targets=()
# The converter the cross builds use (they build none): the release build's, or EGP_HOST_EGOPOSE.
host_egopose=${EGP_HOST_EGOPOSE:-$PWD/build/release/egopose}
common=(-G Ninja -DEGP_WERROR=ON -DEGP_MODELS_DIR="$PWD/build/models")
case "$flavour" in
  release) args=(-DCMAKE_BUILD_TYPE=Release) ;;
  asan)    args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
                 -DEGP_SANITIZE=address,undefined -DEGP_BUILD_BENCH=OFF) ;;
  arm64|arm64-gcc)
    toolchain=toolchains/aarch64-linux-gnu-clang.cmake
    [ "$flavour" = arm64-gcc ] && toolchain=toolchains/aarch64-linux-gnu.cmake
    args=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_TOOLCHAIN_FILE="$PWD/$toolchain" -DEGP_BUILD_BENCH=OFF
          -DEGP_ARM64_PREFIX="$PWD/build/arm64-prefix")
    if [ -x "$host_egopose" ]; then args+=(-DEGP_HOST_EGOPOSE="$host_egopose"); fi ;;
  windows-arm64|windows-x64|windows-arm64-uwp)
    # Zig, wine, mono and the XNNPACK build for this flavour (once; cached outside the tree).
    deps=${flavour%-uwp}
    bash tools/setup_windows.sh "$deps" >&2
    triple=aarch64-windows-gnu
    [ "$flavour" = windows-x64 ] && triple=x86_64-windows-gnu
    args=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_TOOLCHAIN_FILE="$PWD/toolchains/$triple.cmake" -DEGP_BUILD_BENCH=OFF
          -DEGP_WINDOWS_PREFIX="$(bash tools/build_windows_deps.sh "$deps" | tail -1)")
    # -uwp: only the library, compiled as for a UWP app container (WINAPI_FAMILY_APP).
    [ "$flavour" = windows-arm64-uwp ] && args+=(-DEGP_WINDOWS_APP=ON -DEGP_BUILD_TESTS=OFF) && targets=(--target egopose_shared)
    if [ -x "$host_egopose" ]; then args+=(-DEGP_HOST_EGOPOSE="$host_egopose"); fi ;;
  *) echo "build: unknown flavour '$flavour' (release|asan|arm64|arm64-gcc|windows-arm64|windows-x64|windows-arm64-uwp)" >&2; exit 2 ;;
esac
cmake -S . -B "build/$flavour" "${common[@]}" "${args[@]}" >/dev/null
cmake --build "build/$flavour" -j "$jobs" "${targets[@]}"
