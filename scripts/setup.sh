#!/usr/bin/env bash
# Installs every Debian package gaitlab needs. Idempotent: when all are present it only checks.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev          # IK cross-checks, homography / pose maths on the host
  libserialport-dev      # listing serial ports and finding the board by USB VID/PID
  libboost-dev libboost-system-dev  # Boost.Asio serial I/O (works on ptys and real ports)
  libopencv-dev          # capture, image processing, calibration, virtual camera rendering
  libapriltag-dev        # arena tag detection (tag36h11)
  doctest-dev            # unit test framework
  libcli11-dev           # command line parsing of the gaitlab CLI
  libtomlplusplus-dev    # robot / session / arena TOML files
  nlohmann-json3-dev     # JSON output (info, fitness, run-gait)
  libsqlite3-dev         # crash-safe trial journal
  gnuplot-nox            # SVG plots of report.html / comparison.html (run as a subprocess)
  libmujoco-dev          # physics twin
  gcc-avr avr-libc binutils-avr  # firmware for the ATmega328P
  simavr libsimavr-dev libsimavrparts1   # hardware-in-the-loop simulation of the real firmware binary
  avrdude                # flashing the board
  arduino-core-avr       # the real Arduino bootloaders the HIL suite flashes the simulated board through
  clang libclang-rt-14-dev  # libFuzzer target for the frame parser + command handler
  clang-tidy clang-format    # scripts/tidy.sh, scripts/format.sh
  stress-ng              # CI: the hil and simworld suites again with both cores busy
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
