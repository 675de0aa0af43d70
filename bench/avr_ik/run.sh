#!/bin/sh
# ATmega328P bench of five_bar_ik / gait_pose / validate_gait on simavr (libsimavr runner).
# Usage: bench/avr_ik/run.sh [git-rev] [grid_step_mm]   (default: the working tree, 1 mm grid;
# a revision must have the integer IK interface FiveBarSolverQ that ik_bench.cpp calls)
# Needs avr-g++ (5.4), g++ and Debian's libsimavr-dev. Prints cycles, accuracy vs double, sizes.
# AVR_OPT=-O2 overrides -Os; IK_BENCH_PROFILE=1 (and IK_BENCH_PCS=1) add a cycle profile of the IK.
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${BENCH_OUT:-/tmp/avr_ik_bench}
mkdir -p "$out"
src="$root"
if [ -n "$1" ] && [ "$1" != "." ]; then
  src="$out/rev"
  rm -rf "$src" && mkdir -p "$src"
  (cd "$root" && git archive "$1" firmware/core shared) | tar -x -C "$src"
fi
core="$src/firmware/core"
extra=""
[ -f "$core/fast_math.cpp" ] && extra="$core/fast_math.cpp"
intq="$core/servo_map.cpp $core/wire_convert.cpp"
avr-g++ -std=gnu++14 -mmcu=atmega328p ${AVR_OPT:--Os} -fno-exceptions -fno-rtti -Wall -Wextra \
  -ffunction-sections -fdata-sections -Wl,--gc-sections \
  -I "$src/firmware" -I "$src/shared" -o "$out/ik_bench.elf" "$here/ik_bench.cpp" \
  "$core/five_bar_ik.cpp" "$core/foot_path.cpp" "$core/gait_scheduler.cpp" \
  "$core/gait_validation.cpp" "$core/motion.cpp" "$core/defaults.cpp" $extra $intq -lm
# The runner links the same core sources for the host: the integer tick pose must be bit-identical.
g++ -std=gnu++14 -O2 -I "$src/firmware" -I "$src/shared" -o "$out/runner" "$here/runner.cpp" \
  "$core/five_bar_ik.cpp" "$core/foot_path.cpp" "$core/gait_scheduler.cpp" "$core/motion.cpp" \
  "$core/defaults.cpp" $extra $intq -lsimavr
box=$(avr-nm "$out/ik_bench.elf" | awk '$3 == "g_box" {print $1}')
avr-size "$out/ik_bench.elf"
for f in five_bar_ik fast_math; do
  [ -f "$core/$f.cpp" ] && avr-g++ -std=gnu++14 -mmcu=atmega328p -Os -fno-exceptions -fno-rtti \
    -I "$src/firmware" -I "$src/shared" -c "$core/$f.cpp" -o "$out/$f.o" && avr-size "$out/$f.o" | tail -1
done
avr-nm -n "$out/ik_bench.elf" > "$out/ik_bench.syms"
# IK_BENCH_PROFILE=1 adds a per-function cycle profile of the timed calls.
if [ -n "$IK_BENCH_PROFILE" ]; then export IK_BENCH_PROFILE="$out/ik_bench.syms"; fi
"$out/runner" "$out/ik_bench.elf" "$box" "${2:-1}"
