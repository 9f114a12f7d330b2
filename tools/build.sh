#!/usr/bin/env bash
# Configures and builds one flavour into build/<flavour>: release (default) or asan
# (AddressSanitizer + UndefinedBehaviorSanitizer, built with clang).
set -euo pipefail
cd "$(dirname "$0")/.."
flavour=${1:-release}
jobs=${EGP_JOBS:-$(nproc)}
common=(-G Ninja -DEGP_WERROR=ON -DEGP_MODELS_DIR="$PWD/build/models")
case "$flavour" in
  release) args=(-DCMAKE_BUILD_TYPE=Release) ;;
  asan)    args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
                 -DEGP_SANITIZE=address,undefined -DEGP_BUILD_BENCH=OFF) ;;
  *) echo "build: unknown flavour '$flavour' (release|asan)" >&2; exit 2 ;;
esac
cmake -S . -B "build/$flavour" "${common[@]}" "${args[@]}" >/dev/null
cmake --build "build/$flavour" -j "$jobs"
