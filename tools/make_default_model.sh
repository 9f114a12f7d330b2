#!/usr/bin/env bash
# Makes build/models/egopose_default.{egp,input.npy}: the demo's bundled model and input.
# Needs build/release/egopose (tools/build.sh). The export is cached; the conversion always runs
# (about a second) so the .egp always matches the converter that was just built.
set -euo pipefail
cd "$(dirname "$0")/.."
models=build/models
/usr/bin/python3 tools/export_test_models.py --out-dir "$models" --only egopose_op9_256
build/release/egopose convert "$models/egopose_op9_256.onnx" -o "$models/egopose_default.egp" >/dev/null
cp -p "$models/egopose_op9_256.input.npy" "$models/egopose_default.input.npy"
