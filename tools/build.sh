#!/usr/bin/env bash
# Configures and builds one flavour into build/<flavour>. The flavours are CMakePresets.json's
# configure presets (`cmake --list-presets`): release (default), asan (AddressSanitizer +
# UndefinedBehaviorSanitizer, built with clang), arm64 (cross-compiled with clang, tests under
# qemu-aarch64; arm64-gcc: the same with the gcc cross compiler), windows-arm64 and windows-x64
# (egopose.dll, the CLI and the tests cross-compiled with Zig; the x64 tests run under wine64),
# windows-arm64-uwp (only egopose.dll, as for a UWP app container) and device (the library alone).
# What this script adds to a preset is only what lives outside the tree: the arm64 flavours need
# tools/setup_arm64.sh, the Windows ones Zig, wine, mono and their XNNPACK build
# (tools/setup_windows.sh, run from here), whose prefix is passed as EGP_WINDOWS_PREFIX. Cross
# builds convert their parity models with the release build's egopose (the converter is not
# cross-built); EGP_HOST_EGOPOSE names another one.
set -euo pipefail
cd "$(dirname "$0")/.."
flavour=${1:-release}
jobs=${EGP_JOBS:-$(nproc)}
presets=$(cmake --list-presets=configure | sed -n 's/^ *"\([^"]*\)".*/\1/p')
if ! grep -qx -- "$flavour" <<<"$presets"; then
  echo "build: unknown flavour '$flavour' ($(paste -sd'|' <<<"$presets"), from CMakePresets.json)" >&2
  exit 2
fi
args=()
case "$flavour" in
  arm64*|windows-*)
    # The converter the cross builds use (they build none): the release build's, or
    # EGP_HOST_EGOPOSE; without one the real-network tests fail, naming the missing converter.
    host_egopose=${EGP_HOST_EGOPOSE:-$PWD/build/release/egopose}
    [ -x "$host_egopose" ] || host_egopose=
    args+=(-DEGP_HOST_EGOPOSE="$host_egopose") ;;
esac
case "$flavour" in
  windows-*)
    # Zig, wine, mono and the XNNPACK build for this flavour (once; cached outside the tree).
    deps=${flavour%-uwp}
    bash tools/setup_windows.sh "$deps" >&2
    args+=(-DEGP_WINDOWS_PREFIX="$(bash tools/build_windows_deps.sh "$deps" | tail -1)") ;;
esac
cmake --preset "$flavour" "${args[@]}" >/dev/null
cmake --build --preset "$flavour" -j "$jobs"
