#!/usr/bin/env bash
# What the CLI writes is written whole, or the command fails (issue 20):
#   cli_output_test.sh stdout-full  EGOPOSE MODEL FRAME_NV12 WORK_DIR
#     --version, estimate --json and bench --json into /dev/full exit 1 naming standard output.
#   cli_output_test.sh file-limit   EGOPOSE MODEL FRAME_NV12 WORK_DIR
#     with a 1 KiB file-size limit (as a full disk), estimate --overlay and run fail, and no partial
#     picture or .npy is left under its final name.
#   cli_output_test.sh cut-images   EGOPOSE MODEL FRAME_NV12 WORK_DIR
#     a truncated JPEG, a truncated PNG and a PNG with a corrupt chunk are errors naming the file.
# The frame is the 896x504 NV12 test frame (write_test_inputs.cc).
set -uo pipefail
mode=$1 egopose=$2 model=$3 frame=$4 work=$5
estimate=("$egopose" estimate "$model" --frame "$frame" --format nv12 --width 896 --height 504)
rm -rf "$work" && mkdir -p "$work"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_failure WHAT REGEX COMMAND...: exit 1 and stderr matching REGEX.
expect_failure() {
  local what=$1 regex=$2
  shift 2
  "$@" 2>"$work/stderr" >"$work/stdout_or_full"
  local code=$?
  if [ "$code" -ne 1 ]; then fail "$what: exit $code, expected 1"; return; fi
  grep -Eq "$regex" "$work/stderr" || { fail "$what: stderr does not match '$regex': $(cat "$work/stderr")"; return; }
  echo "ok: $what: $(head -1 "$work/stderr")"
}

case "$mode" in
  stdout-full)
    [ -w /dev/full ] || { echo "FAIL: /dev/full is not writable here"; exit 1; }
    for cmd in "--version" "estimate" "bench"; do
      case "$cmd" in
        --version) args=("$egopose" --version) ;;
        estimate) args=("${estimate[@]}" --json) ;;
        bench) args=("$egopose" bench "$model" --runs 1 --json) ;;
      esac
      "${args[@]}" >/dev/full 2>"$work/stderr"
      code=$?
      if [ "$code" -ne 1 ]; then fail "$cmd into /dev/full: exit $code, expected 1"; continue; fi
      grep -q "cannot write standard output: No space left on device" "$work/stderr" ||
        fail "$cmd into /dev/full: stderr says: $(cat "$work/stderr")"
      echo "ok: $cmd into /dev/full: $(tail -1 "$work/stderr")"
    done ;;
  file-limit)
    # SIGXFSZ ignored (inherited through exec): the write fails with EFBIG, as on a full disk.
    trap '' XFSZ
    ( ulimit -f 1; expect_failure "estimate --overlay past the limit" "cannot write '.*overlay.png'" \
        "${estimate[@]}" --overlay "$work/overlay.png"; exit $failures ) || failures=$((failures + 1))
    [ ! -e "$work/overlay.png" ] || fail "a partial overlay.png ($(stat -c %s "$work/overlay.png") bytes) is left under its final name"
    [ ! -e "$work/overlay.png.tmp" ] || fail "the temporary overlay.png.tmp is left behind"
    /usr/bin/python3 -c "import numpy; numpy.save('$work/input.npy', numpy.full((1, 3, 128, 128), 0.5, numpy.float32))" ||
      fail "cannot write the input .npy"
    ( ulimit -f 1; expect_failure "run past the limit" "cannot write '.*\\.npy'" \
        "$egopose" run "$model" --input "$work/input.npy" --output-dir "$work/run"; exit $failures ) ||
      failures=$((failures + 1))
    for f in "$work"/run/*; do
      [ -e "$f" ] || continue
      size=$(stat -c %s "$f")
      # Anything under a final name must be complete: numpy reads the shape it declares, whole.
      /usr/bin/python3 -c "import numpy, sys; numpy.load(sys.argv[1])" "$f" 2>/dev/null ||
        fail "$(basename "$f") ($size bytes) is a partial file under its final name"
    done
    ls "$work"/run/*.tmp >/dev/null 2>&1 && fail "temporary .npy files are left behind: $(ls "$work"/run/*.tmp)" ;;
  cut-images)
    "${estimate[@]}" --overlay "$work/frame.jpg" >/dev/null || fail "cannot write the JPEG frame"
    "${estimate[@]}" --overlay "$work/frame.png" >/dev/null || fail "cannot write the PNG frame"
    for ext in jpg png; do
      size=$(stat -c %s "$work/frame.$ext")
      head -c $((size * 2 / 3)) "$work/frame.$ext" >"$work/cut.$ext"
      expect_failure "a truncated .$ext" "image file '[^']*cut.$ext': it is truncated" \
        "$egopose" estimate "$model" --frame "$work/cut.$ext"
      "$egopose" estimate "$model" --frame "$work/frame.$ext" >/dev/null 2>"$work/stderr" ||
        fail "the whole .$ext is refused: $(cat "$work/stderr")"
    done
    # One byte of the PNG's first IDAT chunk changed: its CRC no longer matches.
    cp "$work/frame.png" "$work/corrupt.png"
    at=$(grep -abo IDAT "$work/corrupt.png" | head -1 | cut -d: -f1)
    printf '\x5a' | dd of="$work/corrupt.png" bs=1 seek=$((at + 40)) conv=notrunc status=none
    expect_failure "a PNG with a corrupt chunk" "image file '[^']*corrupt.png': the CRC of chunk 'IDAT'" \
      "$egopose" estimate "$model" --frame "$work/corrupt.png" ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
if [ "$failures" -ne 0 ]; then echo "$failures failure(s)"; exit 1; fi
echo "all passed"
