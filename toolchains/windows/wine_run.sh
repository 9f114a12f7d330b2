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
# Once in a full suite (1 of ~220 entries, 19:48 UTC 2026-12-16) a program failed in 0.02 s
# without printing a byte, and passed on every rerun: wine did not start it. Every program run
# here prints something (the doctest binaries their seed first), so a failure with no output at
# all is started once more; a failure that says anything is reported as it is.
out=$(mktemp)
err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
for attempt in 1 2; do
  status=0
  "$wine" "$@" >"$out" 2>"$err" || status=$?
  if [ "$status" -ne 0 ] && [ ! -s "$out" ] && [ ! -s "$err" ] && [ "$attempt" = 1 ]; then
    echo "wine_run: $1 exited with $status without any output (wine did not start it); starting it once more" >&2
    continue
  fi
  cat "$out"
  cat "$err" >&2
  exit "$status"
done
