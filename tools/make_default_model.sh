#!/usr/bin/env bash
# Makes build/models/egopose_default.{egp,input.npy} (the seeded-weight opset-9 export, which the
# runtime's tests compare against its PyTorch reference), copies the committed trained model
# models/egopose_syndrill.egp beside it (the demo prefers it), and renders the demo's ground-truth
# sequence into build/demo_sequence (tools/syndrill, cached). Needs build/release/egopose
# (tools/build.sh). The export is cached; the conversion always runs (about a second) so the .egp
# always matches the converter that was just built.
set -euo pipefail
cd "$(dirname "$0")/.."
models=build/models
/usr/bin/python3 tools/export_test_models.py --out-dir "$models" --only egopose_op9_256
build/release/egopose convert "$models/egopose_op9_256.onnx" -o "$models/egopose_default.egp" >/dev/null
cp -p "$models/egopose_op9_256.input.npy" "$models/egopose_default.input.npy"
if [ -f models/egopose_syndrill.egp ]; then
  cp -p models/egopose_syndrill.egp "$models/egopose_syndrill.egp"
fi
sequence=build/demo_sequence
# 81 fields a line (file, R, t, hand, box, visible fraction): an older sequence is made again.
if [ ! -f "$sequence/truth.txt" ] || [ "$(head -n 1 "$sequence/truth.txt" | wc -w)" != 81 ]; then
  /usr/bin/python3 tools/syndrill/make_dataset.py --split sequence --count 90 --seed 3 --raw --out "$sequence" >/dev/null
fi
