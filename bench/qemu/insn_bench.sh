#!/usr/bin/env bash
# Instructions per inference on ARM64, counted under qemu-aarch64 by our TCG plugin
# (insn_count_plugin.c), for our runtime and for ONNX Runtime's arm64 library (from the
# onnxruntime-node npm package) on the same network at 1 thread, and their ratio.
#
#   bash bench/qemu/insn_bench.sh [--model NAME] [--runs R1,R2] [--cpu CPU] [--precision fp16]
#
# --precision fp16 compares our runtime with itself instead: the fp16 .egp (convert --precision
# fp16) run with --precision fp16 (XNNPACK's f16 operators and the FP16 NEON kernels; the CPU
# must have FP16 arithmetic, as cortex-a76 does) against the fp32 .egp in fp32, and reports the
# ratio fp16/fp32 (target <= 0.6). It needs no ONNX Runtime. A count is not a time: an fp16
# vector instruction does twice the lanes of an fp32 one at the same issue rate on the A75, but
# loads, converts and the scalar glue count alike, and memory traffic (halved by fp16) is
# invisible to it.
#
# NAME is an export in build/models (default egopose_op13_256: opset 13 at 256, whose pads ORT
# keeps dynamic, so its Pad+MaxPool fusion bug does not apply). Each program runs the network
# R+1 times in one process at R1 and at R2 (default 1,3); (insns(R2) - insns(R1)) / (R2 - R1)
# cancels start-up, loading and weight packing. CPU (default cortex-a76) is the emulated core:
# the closest qemu 7.2 model to HoloLens 2's Kryo 385 Gold (a Cortex-A75 derivative): ARMv8.2-A
# with fp16 arithmetic and no SVE, but also with the dot product the headset lacks. qemu's
# default `max` adds SVE, which ONNX Runtime's MLAS uses and the A75 lacks, so it flatters ONNX
# Runtime.
#
# The plugin also counts, per process, the SDOT/UDOT (dot-product) and FP16 vector arithmetic
# instructions executed; they are printed under the table and written to the JSON (SDOT/UDOT
# must be 0: only XNNPACK's int8 kernels use them, and cortex-a76 is a fair stand-in only while
# none runs). Its matcher is checked first on dot_probe.c, which executes known numbers of both
# (under -cpu max).
#
# Needs: tools/build.sh release and arm64 (our arm64 egopose; the host one converts the model),
# tools/setup_arm64.sh, and `cd bench/peers && ONNXRUNTIME_NODE_INSTALL=skip npm ci`.
# Writes build/qemu/ (plugin, ort_run, the .egp, logs, insn_bench.json).
set -euo pipefail
cd "$(dirname "$0")/../.."
model=egopose_op13_256 runs=1,3 cpu=cortex-a76 precision=fp32
while (($#)); do
  case "$1" in
    --model) model=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --cpu) cpu=$2; shift 2 ;;
    --precision) precision=$2; shift 2 ;;
    *) echo "usage: bench/qemu/insn_bench.sh [--model NAME] [--runs R1,R2] [--cpu CPU] [--precision fp16]" >&2; exit 2 ;;
  esac
done
if [ "$precision" != fp32 ] && [ "$precision" != fp16 ]; then
  echo "insn_bench: --precision must be fp16 (or fp32, the default: against ONNX Runtime)" >&2
  exit 2
fi
r1=${runs%,*} r2=${runs#*,}
if ! [[ $r1 =~ ^[0-9]+$ && $r2 =~ ^[0-9]+$ ]] || ((r2 <= r1)); then
  echo "insn_bench: --runs wants R1,R2 with R2 > R1" >&2
  exit 2
fi

out=build/qemu
onnx=build/models/$model.onnx
ours=build/arm64/egopose
host=build/release/egopose
ort_lib=$(ls bench/peers/node_modules/onnxruntime-node/bin/napi-v*/linux/arm64/libonnxruntime.so.1 2>/dev/null | head -1 || true)
missing() { echo "insn_bench: $1 is missing; $2" >&2; exit 1; }
[ -f "$onnx" ] || missing "$onnx" "run /usr/bin/python3 tools/export_test_models.py"
[ -x "$ours" ] || missing "$ours" "run tools/setup_arm64.sh and tools/build.sh arm64"
[ -x "$host" ] || missing "$host" "run tools/build.sh release (it converts the model)"
[ "$precision" = fp16 ] || [ -n "$ort_lib" ] ||
  missing "ONNX Runtime's arm64 library" "run: cd bench/peers && ONNXRUNTIME_NODE_INSTALL=skip npm ci"
command -v qemu-aarch64 >/dev/null || missing qemu-aarch64 "run tools/setup_arm64.sh"
mkdir -p "$out"

# The plugin runs inside the host's qemu: a host shared object.
plugin=$out/insn_count_plugin.so
if [ ! -f "$plugin" ] || [ bench/qemu/insn_count_plugin.c -nt "$plugin" ]; then
  gcc -O2 -Wall -Wextra -Werror -shared -fPIC -fvisibility=hidden bench/qemu/insn_count_plugin.c -o "$plugin"
fi
probe=$out/dot_probe
if [ ! -f "$probe" ] || [ bench/qemu/dot_probe.c -nt "$probe" ]; then
  aarch64-linux-gnu-gcc -O2 -Wall -Wextra -Werror -march=armv8.2-a+dotprod+fp16 bench/qemu/dot_probe.c -o "$probe"
fi
ort_run=$out/ort_run
if [ "$precision" = fp32 ] && { [ ! -f "$ort_run" ] || [ bench/qemu/ort_run.cc -nt "$ort_run" ]; }; then
  ort_dir=$(realpath "$(dirname "$ort_lib")")
  aarch64-linux-gnu-g++ -O2 -std=c++17 -Wall -Wextra -Werror bench/qemu/ort_run.cc -o "$ort_run" \
    -L"$ort_dir" -l:libonnxruntime.so.1 -Wl,-rpath,"$ort_dir"
fi
egp=$out/$model.egp
if [ ! -f "$egp" ] || [ "$onnx" -nt "$egp" ] || [ "$host" -nt "$egp" ]; then
  "$host" convert "$onnx" -o "$egp" >/dev/null
fi

egp16=$out/${model}_fp16.egp
if [ "$precision" = fp16 ] && { [ ! -f "$egp16" ] || [ "$onnx" -nt "$egp16" ] || [ "$host" -nt "$egp16" ]; }; then
  "$host" convert "$onnx" --precision fp16 -o "$egp16" >/dev/null
fi

# count NAME R CMD...: guest instructions of one run, from the plugin's out= file.
count() {
  local name=$1 r=$2
  shift 2
  QEMU_CPU=$cpu qemu-aarch64 -plugin "$plugin,out=$out/$name.$r.insns" "$@" >"$out/$name.$r.log" 2>&1 ||
    { cat "$out/$name.$r.log" >&2; echo "insn_bench: $name --runs $r failed" >&2; return 1; }
}
# class_count NAME R CLASS: one line of the plugin's output (insns, sdot_udot, fp16_vector)
class_count() { sed -n "s/^$3 \([0-9]*\)\$/\1/p" "$out/$1.$2.insns"; }
insns() { class_count "$1" "$2" insns; }
per_run() { echo $((($(insns "$1" "$r2") - $(insns "$1" "$r1")) / (r2 - r1))); }
# ratio A_PER B_PER: "0.642"; verdict RATIO: against the 0.6 target
ratio_of() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a / b }'; }
verdict_of() { awk -v r="$1" 'BEGIN { print (r <= 0.6 ? "met" : "NOT met") }'; }
# table HEADING LABEL_A KEY_A LABEL_B KEY_B: the counts at both run counts and per inference
table() {
  printf '%-14s %16s %16s %18s\n' "$1" "insns(R=$r1)" "insns(R=$r2)" "insns/inference"
  printf '%-14s %16s %16s %18s\n' "$2" "$(insns "$3" "$r1")" "$(insns "$3" "$r2")" "$(per_run "$3")"
  printf '%-14s %16s %16s %18s\n' "$4" "$(insns "$5" "$r1")" "$(insns "$5" "$r2")" "$(per_run "$5")"
}
# classes LABEL NAME: the dot-product and FP16 counts of one program's R2 process (start-up included)
classes() {
  printf '%-14s %16s %16s\n' "$1" "$(class_count "$2" "$r2" sdot_udot)" "$(class_count "$2" "$r2" fp16_vector)"
}
# report HEADING LABEL_A KEY_A LABEL_B KEY_B NAME RATIO_LINE: the table, RATIO_LINE, both R2
# processes' instruction classes, and every figure with $ratio in $out/NAME.json (keyed by the labels)
report() {
  table "$1" "$2" "$3" "$4" "$5"
  echo "$7"
  printf '%-14s %16s %16s\n' "R=$r2 process" "SDOT/UDOT" "FP16 vector"
  classes "$2" "$3"
  classes "$4" "$5"
  cat >"$out/$6.json" <<EOF
{"model": "$model", "cpu": "$cpu", "runs": [$r1, $r2], "threads": 1,
 "$2_insns": [$(insns "$3" "$r1"), $(insns "$3" "$r2")], "$4_insns": [$(insns "$5" "$r1"), $(insns "$5" "$r2")],
 "$2_per_inference": $(per_run "$3"), "$4_per_inference": $(per_run "$5"), "ratio": $ratio,
 "sdot_udot": {"$2": $(class_count "$3" "$r2" sdot_udot), "$4": $(class_count "$5" "$r2" sdot_udot)},
 "fp16_vector": {"$2": $(class_count "$3" "$r2" fp16_vector), "$4": $(class_count "$5" "$r2" fp16_vector)}}
EOF
}

# The matcher's positive control: N SDOT + N UDOT and N FP16 FMLA must be counted as such.
probe_n=1000
QEMU_CPU=max qemu-aarch64 -plugin "$plugin,out=$out/probe.1.insns" "$probe" "$probe_n" >"$out/probe.1.log" 2>&1 ||
  { cat "$out/probe.1.log" >&2; echo "insn_bench: dot_probe failed" >&2; exit 1; }
if [ "$(class_count probe 1 sdot_udot)" != $((2 * probe_n)) ] || [ "$(class_count probe 1 fp16_vector)" != "$probe_n" ]; then
  cat "$out/probe.1.insns" >&2
  echo "insn_bench: the plugin miscounts dot_probe's $((2 * probe_n)) SDOT/UDOT and $probe_n FP16 FMLA" >&2
  exit 1
fi

echo "insn_bench: $model on qemu-aarch64 -cpu $cpu, runs $r1 and $r2 (4 emulated processes, 2 at a time)"
start=$SECONDS
pids=()
if [ "$precision" = fp16 ]; then
  for r in "$r1" "$r2"; do
    count ours "$r" "$ours" bench "$egp" --threads 1 --runs "$r" --precision fp32 & pids+=($!)
    count ours16 "$r" "$ours" bench "$egp16" --threads 1 --runs "$r" --precision fp16 & pids+=($!)
    for p in "${pids[@]}"; do wait "$p"; done
    pids=()
  done
  ratio=$(ratio_of "$(per_run ours16)" "$(per_run ours)")
  report egopose fp32 ours fp16 ours16 insn_bench_fp16 \
    "ratio fp16/fp32: $ratio (target <= 0.6: $(verdict_of "$ratio"); $((SECONDS - start)) s)"
  exit 0
fi
for r in "$r1" "$r2"; do
  count ours "$r" "$ours" bench "$egp" --threads 1 --runs "$r" & pids+=($!)
  count ort "$r" "$ort_run" "$onnx" "$r" & pids+=($!)
  for p in "${pids[@]}"; do wait "$p"; done
  pids=()
done
ratio=$(ratio_of "$(per_run ours)" "$(per_run ort)")
report runtime egopose ours onnxruntime ort insn_bench \
  "ratio egopose/onnxruntime: $ratio (target <= 0.6: $(verdict_of "$ratio"); $(sed -n 's/^ort \([^:]*\):.*/ONNX Runtime \1/p' "$out/ort.$r2.log"), $((SECONDS - start)) s)"
