#!/usr/bin/env bash
# Reads the headers of the Windows build's binaries with llvm-readobj and fails on any surprise:
#  - egopose.dll and every .exe are PE files for MACHINE (ARM64 or AMD64);
#  - the DLL exports exactly the functions egopose.h declares with EGOPOSE_API, nothing else;
#  - the DLLs it imports are exactly the committed list (a new import is a deployment change:
#    a UWP package may only use what the app container allows).
# Usage: check_pe_headers.sh BUILD_DIR MACHINE EXPECTED_IMPORTS_FILE HEADER
set -euo pipefail
build=$1 machine=$2 expected=$3 header=$4
readobj=$(command -v llvm-readobj || command -v llvm-readobj-14 || true)
[ -n "$readobj" ] || { echo "check_pe_headers: llvm-readobj not found (apt-get install llvm)"; exit 1; }
dll=$build/egopose.dll
[ -f "$dll" ] || { echo "check_pe_headers: $dll is missing"; exit 1; }
fail=0

mapfile -t exes < <(find "$build" -maxdepth 3 -name '*.exe' | sort)
((${#exes[@]})) || { echo "check_pe_headers: no .exe under $build"; exit 1; }
for f in "$dll" "${exes[@]}"; do
  got=$("$readobj" --file-headers "$f" | sed -n 's/^ *Machine: IMAGE_FILE_MACHINE_\([A-Z0-9]*\).*/\1/p')
  if [ "$got" != "$machine" ]; then
    echo "check_pe_headers: $f: machine '$got', expected $machine"
    fail=1
  fi
done
echo "check_pe_headers: ${#exes[@]} executables and egopose.dll are $machine PE files"

declared=$(grep -oE '^EGOPOSE_API [^(]*\b(egopose_[a-z0-9_]+)\(' "$header" | grep -oE 'egopose_[a-z0-9_]+\($' | tr -d '(' | sort)
exported=$("$readobj" --coff-exports "$dll" | sed -n 's/^ *Name: //p' | sort)
if [ "$declared" != "$exported" ]; then
  echo "check_pe_headers: the exports differ from egopose.h (< declared, > exported):"
  diff <(echo "$declared") <(echo "$exported") || true
  fail=1
else
  echo "check_pe_headers: exports: the $(wc -l <<<"$exported") egopose_* functions of egopose.h, nothing else"
fi

imports=$("$readobj" --coff-imports "$dll" | sed -n 's/^ *Name: \(.*\.dll\)$/\1/Ip' | sort -f | uniq)
echo "check_pe_headers: egopose.dll imports: $(echo $imports)"
if [ "$imports" != "$(sort -f "$expected" | uniq)" ]; then
  echo "check_pe_headers: the imported DLLs differ from $expected (< expected, > now):"
  diff <(sort -f "$expected" | uniq) <(echo "$imports") || true
  fail=1
fi
exit $fail
