#!/usr/bin/env bash
# Installs the Debian 12 packages egopose needs, and nothing when they are all there already.
# Usage: tools/setup.sh [--peers]   (--peers adds ONNX Runtime from npm for bench/peers)
# Runs as root with no terminal; the only network it needs is Debian's and npm's registries.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config
  libxnnpack-dev libpthreadpool-dev libcpuinfo-dev        # kernels (xnnpack.h includes pthreadpool.h)
  libflatbuffers-dev flatbuffers-compiler                 # the .egp format
  libeigen3-dev libopencv-core-dev libopencv-imgproc-dev  # pose math, pre-processing twin
  libopencv-imgcodecs-dev                                 # the CLI's PNG/JPEG frames and overlays
  doctest-dev libbenchmark-dev                            # tests, benchmarks
  libonnx-dev libprotobuf-dev protobuf-compiler           # converter
  python3 python3-numpy python3-torch python3-onnx        # reference network and export
  python3-opencv                                          # synthetic drill renderer (tools/syndrill)
  clang lld libclang-rt-14-dev                            # sanitizer builds and the fuzzer
)

bash tools/apt_install_missing.sh setup "${packages[@]}"

# The reference side needs Debian's interpreter, not whatever python3 is first on PATH.
if ! /usr/bin/python3 -c "import torch, onnx, numpy, cv2" 2>/dev/null; then
  echo "setup: /usr/bin/python3 cannot import torch/onnx/numpy/cv2; install python3-torch python3-onnx python3-numpy python3-opencv" >&2
  exit 1
fi

if [ "${1:-}" = "--peers" ]; then
  command -v npm >/dev/null || { echo "setup: npm is needed for the ONNX Runtime peer (apt-get install npm)" >&2; exit 1; }
  if [ ! -f bench/peers/node_modules/onnxruntime-node/package.json ]; then
    echo "setup: installing onnxruntime-node (npm) for the peer benchmark"
    # The default postinstall fetches a CUDA provider from outside the registry; skip it.
    (cd bench/peers && ONNXRUNTIME_NODE_INSTALL=skip npm install --no-audit --no-fund >/tmp/egopose-npm.log 2>&1) ||
      { tail -20 /tmp/egopose-npm.log >&2; echo "setup: npm install failed" >&2; exit 1; }
  fi
fi
echo "setup: all dependencies present"
