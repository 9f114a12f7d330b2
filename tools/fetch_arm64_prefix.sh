#!/usr/bin/env bash
# Unpacks Debian's arm64 XNNPACK, pthreadpool and cpuinfo into a project-local prefix for the
# ARM64 cross build (toolchains/aarch64-*.cmake read it through EGP_ARM64_PREFIX).
# Usage: tools/fetch_arm64_prefix.sh [PREFIX]   (default build/arm64-prefix)
#
# Why a prefix: libxnnpack*/libpthreadpool* are Multi-Arch: none, so apt would remove the amd64
# ones (and python3-torch with them) to install the arm64 ones, and libcpuinfo-dev:arm64 aborts
# on a file shared with the amd64 package. `apt-get download` + `dpkg-deb -x` installs nothing:
# the system's packages are not touched. Needs arm64 as a dpkg foreign architecture (for the
# package lists; tools/setup_arm64.sh adds it). Does nothing when the prefix is up to date.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=$(realpath -m "${1:-${EGP_ARM64_PREFIX:-build/arm64-prefix}}")
debs="$prefix.debs"
packages=(libxnnpack0 libxnnpack-dev libpthreadpool0 libpthreadpool-dev libcpuinfo0 libcpuinfo-dev)

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "fetch_arm64_prefix: arm64 is not a dpkg foreign architecture; run tools/setup_arm64.sh" \
       "(or: dpkg --add-architecture arm64 && apt-get update)" >&2
  exit 1
fi

# What the prefix should hold: package=version for each, from apt's candidates (one apt-cache
# call: each costs seconds). A fresh `dpkg --add-architecture` has no arm64 lists yet.
candidates() {
  apt-cache policy "${packages[@]/%/:arm64}" 2>/dev/null |
    awk '/^[^ ].*:$/ {p=$1; sub(/:arm64:$/, "", p)} /^  Candidate:/ && $2 != "(none)" {print p "=" $2}'
}
wanted=$(candidates)
if [ "$(grep -c . <<<"$wanted")" != "${#packages[@]}" ] && [ "$(id -u)" = 0 ]; then
  apt-get update -q >/dev/null
  wanted=$(candidates)
fi
if [ "$(grep -c . <<<"$wanted")" != "${#packages[@]}" ]; then
  echo "fetch_arm64_prefix: apt has no arm64 candidate for some of ${packages[*]}; run apt-get update" >&2
  exit 1
fi
stamp="$prefix/.egp_prefix_packages"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$wanted" ] &&
   [ -f "$prefix/usr/include/xnnpack.h" ]; then
  echo "fetch_arm64_prefix: $prefix is up to date"
  exit 0
fi

echo "fetch_arm64_prefix: unpacking ${packages[*]} (arm64) into $prefix"
rm -rf "$prefix" "$debs"
mkdir -p "$prefix" "$debs"
specs=()
while IFS= read -r line; do [ -n "$line" ] && specs+=("${line%%=*}:arm64=${line#*=}"); done <<<"$wanted"
# apt-get download as root warns that it runs unsandboxed; harmless, so it stays quiet.
(cd "$debs" && apt-get download -q "${specs[@]}" >/dev/null 2>"$debs/download.log") ||
  { cat "$debs/download.log" >&2; echo "fetch_arm64_prefix: apt-get download failed" >&2; exit 1; }
for d in "$debs"/*.deb; do dpkg-deb -x "$d" "$prefix"; done
# The -dev packages' CMake configs are broken (cpuinfo's names a non-existent libclog path) and
# unused: dependencies.cmake finds these libraries by path. Drop them so nothing picks them up.
rm -rf "$prefix/usr/lib/cmake" "$prefix/usr/share"
printf '%s' "$wanted" >"$stamp"
rm -rf "$debs"
echo "fetch_arm64_prefix: done ($(find "$prefix" -name '*.so*' | wc -l) libraries)"
