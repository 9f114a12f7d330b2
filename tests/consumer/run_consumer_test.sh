#!/usr/bin/env bash
# Installs egopose as a device build would (no tests, benchmarks, converter or OpenCV), then
# builds tests/consumer against the installed tree with find_package(egopose) and runs it, and
# checks egopose.pc with pkg-config.
#   run_consumer_test.sh SOURCE_DIR WORK_DIR MODEL.egp
set -euo pipefail
src=$1 work=$2 model=$3
jobs=${EGP_JOBS:-2}
rm -rf "$work"
mkdir -p "$work"
step() { echo "consumer test: $*"; }

step "configure a device-style egopose (tests, bench, converter off; OpenCV disabled)"
cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DEGP_BUILD_TESTS=OFF \
  -DEGP_BUILD_BENCH=OFF -DEGP_BUILD_CONVERTER=OFF -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON \
  -DCMAKE_INSTALL_PREFIX="$work/prefix" >"$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j "$jobs" >"$work/build.log" || { tail -30 "$work/build.log"; exit 1; }
cmake --install "$work/build" >"$work/install.log"

lib=$(ls "$work"/prefix/lib*/libegopose.so.* 2>/dev/null | head -1)
[ -n "$lib" ] || { echo "consumer test: no versioned libegopose.so.* installed"; exit 1; }
soname=$(readelf -d "$lib" | sed -n 's/.*SONAME.*\[\(.*\)\]/\1/p')
step "installed $(basename "$lib") (SONAME $soname)"
[ -n "$soname" ] || { echo "consumer test: libegopose has no SONAME"; exit 1; }
if readelf -d "$lib" | grep -qi opencv; then echo "consumer test: the device library links OpenCV"; exit 1; fi
for f in include/egopose.h bin/egopose; do
  [ -e "$work/prefix/$f" ] || { echo "consumer test: $f was not installed"; exit 1; }
done

step "build tests/consumer with find_package(egopose)"
cmake -S "$src/tests/consumer" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  >"$work/consumer-configure.log" || { cat "$work/consumer-configure.log"; exit 1; }
cmake --build "$work/consumer" >"$work/consumer-build.log" || { cat "$work/consumer-build.log"; exit 1; }
# The consumer's compile line must carry no project flags (warnings) and no private include dirs.
if grep -E -- '-Wshadow|-Wpedantic|eigen3' "$work/consumer/compile_commands.json" "$work/consumer/build.ninja" 2>/dev/null; then
  echo "consumer test: egopose leaks its build flags or private dependencies into the consumer"; exit 1
fi
"$work/consumer/consumer_shared" "$model"
"$work/consumer/consumer_static" "$model"

step "build the consumer with pkg-config egopose"
flags=$(PKG_CONFIG_PATH=$(dirname "$lib")/pkgconfig pkg-config --cflags --libs egopose)
cc -std=c99 -o "$work/consumer_pc" "$src/tests/consumer/consumer.c" $flags -lm
LD_LIBRARY_PATH=$(dirname "$lib") "$work/consumer_pc" "$model"
step "passed"
