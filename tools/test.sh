#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine: install, export the test models once,
# then build and run every test in three flavours — Release, AddressSanitizer +
# UndefinedBehaviorSanitizer, and the ARM64 cross build under qemu-aarch64 (after Release, whose
# egopose converts the models it runs; EGP_TEST_ARM64=0 leaves it out) — and print one closing
# line "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
bash tools/setup.sh || exit 1
/usr/bin/python3 tools/export_test_models.py --out-dir build/models || exit 1
# The corpus of equivalent exports (same weights, heads written differently) for the converter's
# general data-movement path; cached like the test models.
/usr/bin/python3 tools/export_equivalents.py --out-dir build/models_equivalent || exit 1

passed=0 failed=0
run_flavour() {
  local flavour=$1
  if ! bash tools/build.sh "$flavour"; then
    echo "test: the $flavour build failed"
    failed=$((failed + 1))
    return
  fi
  local log="build/$flavour/ctest.log"
  (cd "build/$flavour" && ctest --output-on-failure -j "${EGP_TEST_JOBS:-2}" --timeout 900) 2>&1 | tee "$log"
  # ctest's summary: "100% tests passed, 0 tests failed out of 42"
  local line total bad
  line=$(grep -E "tests passed, [0-9]+ tests failed out of [0-9]+" "$log" | tail -1)
  if [ -z "$line" ]; then
    echo "test: no ctest summary for $flavour"
    failed=$((failed + 1))
    return
  fi
  bad=$(sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\1/' <<<"$line")
  total=$(sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\2/' <<<"$line")
  passed=$((passed + total - bad))
  failed=$((failed + bad))
  echo "test: $flavour: $((total - bad)) passed, $bad failed ($((SECONDS - start)) s so far)"
}

run_flavour release
run_flavour asan
if [ "${EGP_TEST_ARM64:-1}" != 0 ]; then
  arm64_start=$SECONDS
  if bash tools/setup_arm64.sh; then
    run_flavour arm64
  else
    echo "test: the arm64 set-up failed"
    failed=$((failed + 1))
  fi
  echo "test: arm64 took $((SECONDS - arm64_start)) s"
fi
echo "test: total time $((SECONDS - start)) s"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
