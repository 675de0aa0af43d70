#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs an unattended training session
# against the emulated robot (the real firmware core in gaitlab-emu driving the MuJoCo twin)
# seen by the virtual camera. Arguments are passed to `gaitlab train` and override the
# defaults (e.g. --generations 3, --seed 7, --out DIR, --robot /dev/ttyUSB0 --camera /dev/video0).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs="${GAITLAB_JOBS:-$(nproc)}"
cmake --preset host >/dev/null
cmake --build --preset host -j "$jobs" --target gaitlab gaitlab-emu
out="out/session-$(date +%Y%m%d-%H%M%S)"
exec build/host/bin/gaitlab train --robot sim --camera sim --out "$out" "$@"
