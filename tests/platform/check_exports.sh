#!/usr/bin/env bash
# Checks that a shared library's dynamic symbol table defines only egopose_* symbols, and enough
# of them to be the C API (egopose.h).
#   check_exports.sh NM LIBRARY MIN_COUNT
set -euo pipefail
nm=$1 lib=$2 min=$3
defined=$("$nm" -D --defined-only "$lib" | awk 'NF == 3 {print $3}')
api=$(grep -c '^egopose_' <<<"$defined" || true)
stray=$(grep -v '^egopose_' <<<"$defined" || true)
echo "$lib: $api egopose_* symbols"
if [ -n "$stray" ]; then
  echo "stray exports (only egopose_* may leave the library):"
  echo "$stray"
  exit 1
fi
if [ "$api" -lt "$min" ]; then
  echo "expected at least $min egopose_* symbols"
  exit 1
fi
