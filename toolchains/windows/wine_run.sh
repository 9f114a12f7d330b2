#!/usr/bin/env bash
# Runs a Windows x64 program under Debian's wine64: the CMAKE_CROSSCOMPILING_EMULATOR of the
# windows-x64 build. One wine prefix in the cache folder (made by tools/setup_windows.sh, or on
# first use), no debug chatter, no prompts to install Mono or Gecko. The program's exit code is
# wine's. Unix paths work as they are: wine maps / to drive Z:.
set -euo pipefail
cache=${EGP_CACHE_DIR:-$HOME/.cache/egopose}
export WINEPREFIX=${EGP_WINEPREFIX:-$cache/wine64-prefix}
export WINEDEBUG=${WINEDEBUG:--all}
export WINEDLLOVERRIDES=${WINEDLLOVERRIDES:-mscoree,mshtml=}
wine=/usr/lib/wine/wine64
[ -x "$wine" ] || { echo "wine_run: $wine is missing; run tools/setup_windows.sh" >&2; exit 1; }
exec "$wine" "$@"
