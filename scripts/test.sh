#!/usr/bin/env bash
# The test command: installs what is missing, builds the host preset (firmware core, emulator,
# host programs, the AVR firmware for the HIL suite, tests) and runs every test with ctest.
# Extra arguments go to ctest (e.g. -L protocol, -R failsafe).
# GAITLAB_WERROR=ON in the environment makes every compiler warning an error (CI sets it); OFF
# turns that off again. Unset, the build directory keeps what it had (default OFF).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs="${GAITLAB_JOBS:-$(nproc)}"
configure=(cmake --preset host)
if [ -n "${GAITLAB_WERROR:-}" ]; then
  configure+=("-DGAITLAB_WERROR=$GAITLAB_WERROR")
fi
"${configure[@]}" >/dev/null
cmake --build --preset host -j "$jobs"
ctest --preset host -j "$jobs" "$@"
