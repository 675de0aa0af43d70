#!/usr/bin/env bash
# The test command: installs what is missing, builds the host preset (firmware core, emulator,
# host programs, the AVR firmware for the HIL suite, tests) and runs every test with ctest.
# Extra arguments go to ctest (e.g. -L protocol, -R failsafe).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs="${GAITLAB_JOBS:-$(nproc)}"
cmake --preset host >/dev/null
cmake --build --preset host -j "$jobs"
ctest --preset host -j "$jobs" "$@"
