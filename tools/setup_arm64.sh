#!/usr/bin/env bash
# Installs what the ARM64 cross build and its emulated tests need, and nothing when it is all
# there already: the gcc cross toolchain and qemu-user (clang/lld come from tools/setup.sh), the
# arm64 packages that co-install with the amd64 ones (multiarch), and a project-local prefix for
# the ones that cannot (tools/fetch_arm64_prefix.sh).
# Usage: tools/setup_arm64.sh   (as root; the only network it needs is Debian's registry)
#
# Expect the first run to upgrade ~40 amd64 packages (libc6, systemd, openssl, ...): Multi-Arch:
# same packages must be at one version on both architectures, and the arm64 candidates are newer
# point releases. --no-remove makes apt fail rather than remove anything (python3-torch and
# libxnnpack-dev:amd64 must stay).
set -euo pipefail
cd "$(dirname "$0")/.."

# libc6-dev-arm64-cross is only a Recommends of the cross compilers, which are installed with
# --no-install-recommends like tools/setup.sh does. (The multiarch step below is the verified
# recipe as it was run, recommends included.)
host_packages=(gcc-aarch64-linux-gnu g++-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user)
# OpenCV for the pre-processing twin the tests compare against; flatbuffers for the .egp format;
# cpuinfo0 is the runtime library XNNPACK and the kernels' ISA detection load.
arm64_packages=(libopencv-core-dev:arm64 libopencv-imgproc-dev:arm64 libflatbuffers-dev:arm64 libcpuinfo0:arm64)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
need_root() {
  if [ "$(id -u)" != 0 ]; then
    echo "setup_arm64: $1; run this script as root" >&2
    exit 1
  fi
}
apt_install() {  # one transaction, quiet unless it fails
  local log=/tmp/egopose-apt-arm64.log
  if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-remove "$@" >"$log" 2>&1; then
    tail -20 "$log" >&2
    echo "setup_arm64: apt-get install failed (full log: $log)" >&2
    exit 1
  fi
}

updated=0
missing=()
for p in "${host_packages[@]}"; do installed "$p" || missing+=("$p"); done
if ((${#missing[@]})); then
  need_root "missing ${missing[*]}"
  echo "setup_arm64: installing ${missing[*]}"
  apt-get update -q >/dev/null && updated=1
  apt_install --no-install-recommends "${missing[@]}"
fi

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  need_root "arm64 is not a dpkg foreign architecture"
  echo "setup_arm64: adding arm64 as a dpkg foreign architecture"
  dpkg --add-architecture arm64
  updated=0
fi

missing=()
for p in "${arm64_packages[@]}"; do installed "$p" || missing+=("$p"); done
if ((${#missing[@]})); then
  need_root "missing ${missing[*]}"
  ((updated)) || { apt-get update -q >/dev/null && updated=1; }
  echo "setup_arm64: installing ${missing[*]} (multiarch; upgrades the matching amd64 packages)"
  apt_install "${missing[@]}"
fi

bash tools/fetch_arm64_prefix.sh
echo "setup_arm64: all ARM64 dependencies present"
