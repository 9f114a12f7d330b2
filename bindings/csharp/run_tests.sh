#!/usr/bin/env bash
# Builds the C# binding and its test with mono's mcs and runs it against BUILD/platform/libegopose.so
# on MODEL (the bundled model). The C structs' sizes come from the C compiler, so a field added to
# egopose.h but not to EgoPose.cs fails here.
# Usage: bindings/csharp/run_tests.sh [BUILD] [MODEL]   (defaults: build/release, build/models/egopose_default.egp)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=$(realpath "${1:-build/release}")
libdir=$build/platform
model=${2:-build/models/egopose_default.egp}
out=$build/csharp
command -v mcs >/dev/null && command -v mono >/dev/null || { echo "csharp: mcs/mono missing (tools/setup_windows.sh)"; exit 1; }
[ -f "$libdir/libegopose.so" ] || { echo "csharp: $libdir/libegopose.so is missing (tools/build.sh release)"; exit 1; }
mkdir -p "$out"
cc -std=c99 -I. -o "$out/struct_sizes" bindings/csharp/tests/struct_sizes.c
mcs -nologo -unsafe -warnaserror -out:"$out/EgoPoseTest.exe" bindings/csharp/EgoPose.cs bindings/csharp/tests/EgoPoseTest.cs
LD_LIBRARY_PATH="$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" mono "$out/EgoPoseTest.exe" "$model" "$("$out/struct_sizes")"
