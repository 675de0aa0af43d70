#!/usr/bin/env bash
# Formats the tree's C++ sources with clang-format and the root .clang-format.
# usage: scripts/format.sh [--check] [FILE...]
#   (no option)  rewrites the files in place
#   --check      changes nothing; lists each file that differs from its formatted self and
#                exits 1 when there is one (for CI)
# Without FILE arguments: every C++ source git tracks (*.cpp, *.h, *.hpp, *.cc, *.c).
# clang-format 14 is the reference version: another version may lay some lines out differently.
set -euo pipefail
cd "$(dirname "$0")/.."

check=0
if [ "${1:-}" = "--check" ]; then
  check=1
  shift
fi
case "${1:-}" in
  -*) echo "format.sh: unknown option '$1' (usage: scripts/format.sh [--check] [FILE...])" >&2; exit 2 ;;
esac

cf="$(command -v clang-format-14 || command -v clang-format || true)"
if [ -z "$cf" ]; then
  echo "format.sh: clang-format not found (Debian package clang-format; scripts/setup.sh installs it)" >&2
  exit 2
fi
version="$("$cf" --version | grep -o 'version [0-9]*' | grep -o '[0-9]*$' || true)"
if [ "$version" != 14 ]; then
  echo "format.sh: warning: $cf is version ${version:-unknown}, the style is tuned for 14" >&2
fi

if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files -- '*.cpp' '*.h' '*.hpp' '*.cc' '*.c')
fi
if [ "${#files[@]}" -eq 0 ]; then
  echo "format.sh: no files to format" >&2
  exit 2
fi

for f in "${files[@]}"; do
  case "$f" in
    *.cpp|*.h|*.hpp|*.cc|*.c) ;;
    *) echo "format.sh: $f: not a C++ source (.cpp, .h, .hpp, .cc, .c)" >&2; exit 2 ;;
  esac
  if [ ! -f "$f" ]; then
    echo "format.sh: $f: no such file" >&2
    exit 2
  fi
done
if [ "$check" -eq 0 ]; then
  printf '%s\0' "${files[@]}" | xargs -0 "$cf" -i --style=file
  echo "format.sh: formatted ${#files[@]} files"
  exit 0
fi

# One clang-format run; --dry-run reports each place a file differs ("FILE:LINE:COL: warning: code should be clang-formatted").
report="$(printf '%s\0' "${files[@]}" | xargs -0 "$cf" --style=file --dry-run 2>&1 || true)"
if grep -q 'code should be clang-formatted' <<<"$report"; then
  grep 'code should be clang-formatted' <<<"$report" | cut -d: -f1 | uniq -c |
    awk '{print $2 ": " $1 " places differ from the formatted file"}'
  n="$(grep 'code should be clang-formatted' <<<"$report" | cut -d: -f1 | sort -u | wc -l)"
  echo "format.sh: $n of ${#files[@]} files need formatting; run bash scripts/format.sh" >&2
  exit 1
fi
if [ -n "$report" ]; then
  echo "$report" >&2
  echo "format.sh: clang-format failed" >&2
  exit 2
fi
echo "format.sh: all ${#files[@]} files formatted"
