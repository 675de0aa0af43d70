#!/usr/bin/env bash
# Runs clang-tidy (checks in the root .clang-tidy) over the project's sources, with the compile
# commands of the host preset (build/host/compile_commands.json), and prints each finding once
# with a count per check. Exit status 1 on any finding (or a file clang-tidy cannot parse).
# usage: scripts/tidy.sh [REGEX...]   REGEX picks files by path (default: every source of the
#                                     tree in the host build), e.g. scripts/tidy.sh firmware/core
# The firmware's AVR target layer (firmware/targets/atmega328p) is built only by avr-gcc, so it
# has no host compile command and is not checked. GAITLAB_JOBS sets the parallel runs (default 2).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bash scripts/setup.sh >/dev/null
cmake --preset host >/dev/null  # (re)writes build/host/compile_commands.json

rct="$(command -v run-clang-tidy-14 || command -v run-clang-tidy || true)"
tidy="$(command -v clang-tidy-14 || command -v clang-tidy || true)"
if [ -z "$rct" ] || [ -z "$tidy" ]; then
  echo "tidy.sh: run-clang-tidy / clang-tidy not found (Debian package clang-tidy; scripts/setup.sh installs it)" >&2
  exit 2
fi

# The tree's own sources only (nothing CMake generates under build/).
dirs="(firmware|shared|host|hil|tests|bench|fuzz)"
files=("^$root/$dirs/")
if [ $# -gt 0 ]; then
  files=()
  for r in "$@"; do files+=("^$root/.*$r"); done
fi

# The compile commands are GCC's: clang does not know GCC's -Wlogical-op, -Wduplicated-cond and
# -Wduplicated-branches (cmake/warnings.cmake). GCC itself rejects a warning flag it does not
# know, so telling clang to pass over unknown ones hides nothing the build would catch.
log="$root/build/tidy.log"
rc=0
"$rct" -quiet -j "${GAITLAB_JOBS:-2}" -p build/host -clang-tidy-binary "$tidy" \
  -extra-arg=-Wno-unknown-warning-option \
  -header-filter="^$root/$dirs/" "${files[@]}" >"$log" 2>&1 || rc=$?

# Plain text (run-clang-tidy asks for colours), paths relative to the tree, "a/../" folded; a
# header's finding is reported by every file that includes it: each once.
plain="$(sed -e 's/\x1b\[[0-9;]*m//g' -e 's/,-warnings-as-errors\]$/]/' "$log" |
  sed -E -e "s|^$root/||" -e ':a' -e 's|[^/:]+/\.\./||' -e 'ta')"
findings="$(grep -E '^[^ ].*:[0-9]+:[0-9]+: (warning|error): .*\[[a-z0-9.,-]+\]$' <<<"$plain" | sort -u || true)"
errors="$(grep -E ': (fatal )?error: ' <<<"$plain" | grep -vE '\[[a-z0-9.,-]+\]$' | sort -u || true)"
if [ -n "$findings" ]; then
  echo "$findings"
  echo "== findings per check"
  grep -oE '\[[a-z0-9.,-]+\]$' <<<"$findings" | sort | uniq -c | sort -rn
fi
if [ -n "$errors" ]; then
  echo "== clang-tidy could not compile:"
  echo "$errors"
fi
n="$(grep -c . <<<"$findings" || true)"
if [ "$rc" -ne 0 ] || [ -n "$findings" ] || [ -n "$errors" ]; then
  echo "tidy.sh: ${n} findings (full output in $log)" >&2
  exit 1
fi
echo "tidy.sh: no findings"
