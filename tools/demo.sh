#!/usr/bin/env bash
# The demo from a fresh Debian 12 machine: install, build (Release), make the bundled default
# model (the seeded-weight opset-9 export, converted to .egp) and run `egopose demo` on it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh release
bash tools/make_default_model.sh
exec build/release/egopose demo --model-dir build/models "$@"
