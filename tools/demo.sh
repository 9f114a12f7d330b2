#!/usr/bin/env bash
# The demo from a fresh Debian 12 machine: install, build (Release), make the bundled default
# model (the trained models/egopose_syndrill.egp; the seeded-weight stand-in beside it) and the
# rendered ground-truth sequence, and run `egopose demo` on it: pose errors per frame and in the
# summary, tracking crop on and off. Extra arguments go to `egopose demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh release
bash tools/make_default_model.sh
exec build/release/egopose demo --model-dir build/models --sequence build/demo_sequence --frames 90 "$@"
