#!/usr/bin/env bash
# Installs the Debian packages among the arguments that dpkg does not have, in one apt
# transaction (it either installs everything or fails loudly, never half), and nothing when all
# are there. Shared by the set-up scripts.
#   tools/apt_install_missing.sh WHO PACKAGE...   (WHO names the caller in messages)
set -euo pipefail
who=$1
shift
missing=()
for p in "$@"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
((${#missing[@]})) || exit 0
if [ "$(id -u)" != 0 ]; then
  echo "$who: missing packages: ${missing[*]}" >&2
  echo "$who: run this script as root (or: sudo apt-get install ${missing[*]})" >&2
  exit 1
fi
echo "$who: installing ${#missing[@]} Debian packages: ${missing[*]}"
log=/tmp/egopose-apt-$who.log
export DEBIAN_FRONTEND=noninteractive
apt-get update -q >/dev/null
if ! apt-get install -y -q --no-install-recommends "${missing[@]}" >"$log" 2>&1; then
  tail -20 "$log" >&2
  echo "$who: apt-get install failed (full log: $log)" >&2
  exit 1
fi
