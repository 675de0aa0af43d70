#!/usr/bin/env bash
# The main job's speed: runs `gaitlab train --robot sim --camera sim` (the default session, or the
# arguments given, e.g. --generations 2 --seed 1) and prints its wall and CPU time, the virtual
# time and x real time, and where the wall time went (firmware, physics, render, track, link,
# rest = trainer, GA and journal), from the session's own summary line.
# Usage: bench/main_job/run.sh [--stress] [gaitlab train arguments]
#   --stress  also runs the same session beside `stress-ng --cpu 2` (both cores kept busy) and
#             compares the two trials.csv files with cmp (the sim world is lock-step: they must
#             be identical).
# Needs build/host/bin/gaitlab (cmake --build build/host --target gaitlab). BENCH_OUT: where the
# sessions go (default /tmp/gaitlab_main_job_bench).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
gaitlab="$root/build/host/bin/gaitlab"
out=${BENCH_OUT:-/tmp/gaitlab_main_job_bench}
stress=0
if [ "${1:-}" = "--stress" ]; then
  stress=1
  shift
fi
[ -x "$gaitlab" ] || { echo "bench/main_job: $gaitlab is not built" >&2; exit 1; }
mkdir -p "$out"

# run NAME: one session into $out/NAME; prints its figures.
run() {
  local name=$1 dir="$out/$1"
  rm -rf "$dir"
  local t0 t1
  t0=$(date +%s.%N)
  "$gaitlab" train --robot sim --camera sim --out "$dir" "${@:2}" > "$dir.log" 2>&1 ||
    { echo "bench/main_job: $name failed, see $dir.log" >&2; tail -5 "$dir.log" >&2; exit 1; }
  t1=$(date +%s.%N)
  local line
  line=$(grep '^sim: ' "$dir.log" | tail -1)
  echo "== $name: $(grep '^session complete' "$dir.log" | tail -1)"
  echo "$line" | awk -v wall="$(echo "$t1 - $t0" | bc)" '
    {
      virt = $2; sub(/^.*virtual in /, "", $0)
      match($0, /physics [0-9.e+-]+ s/); phys = substr($0, RSTART + 8, RLENGTH - 10)
      match($0, /firmware [0-9.e+-]+ s/); fw = substr($0, RSTART + 9, RLENGTH - 11)
      match($0, /render [0-9.e+-]+ s/); ren = substr($0, RSTART + 7, RLENGTH - 9)
      match($0, /track [0-9.e+-]+ s/); trk = substr($0, RSTART + 6, RLENGTH - 8)
      match($0, /vision inline [0-9.e+-]+ s/); vis = substr($0, RSTART + 14, RLENGTH - 16)
      match($0, /link [0-9.e+-]+ s/); lnk = substr($0, RSTART + 5, RLENGTH - 7)
      match($0, /rest [0-9.e+-]+ s/); rest = substr($0, RSTART + 5, RLENGTH - 7)
      match($0, /cpu [0-9.e+-]+ s/); cpu = substr($0, RSTART + 4, RLENGTH - 6)
      printf "   virtual %.0f s, wall %.1f s (x%.1f real time), cpu %.1f s (all threads)\n", virt, wall, virt / wall, cpu
      printf "   wall: physics %.1f, firmware %.2f, render %.1f, track %.1f, vision other %.2f, link %.2f, rest (trainer, GA, journal) %.1f s\n",
             phys, fw, ren, trk, vis - ren - trk, lnk, rest
    }'
}

run quiet "$@"
if [ "$stress" = 1 ]; then
  command -v stress-ng > /dev/null || { echo "bench/main_job: stress-ng is not installed" >&2; exit 1; }
  stress-ng --cpu 2 --quiet &
  pid=$!
  trap 'kill $pid 2> /dev/null || true' EXIT
  run loaded "$@"
  kill $pid
  wait $pid 2> /dev/null || true
  trap - EXIT
  if cmp "$out/quiet/trials.csv" "$out/loaded/trials.csv"; then
    echo "trials.csv quiet vs loaded: identical"
  else
    echo "trials.csv quiet vs loaded: DIFFERENT" >&2
    exit 1
  fi
fi
