#!/usr/bin/env bash
# Kill/resume measurement of the sim world (issue 13): one uninterrupted
# `gaitlab train --robot sim --camera sim` session, then KILLS sessions of the same seed, each
# SIGKILLed at a random moment of its run and resumed with `gaitlab train --resume DIR` until
# it completes; each one's trials.csv is compared (cmp) with the uninterrupted run's.
#   bash scripts/kill_resume.sh [--kills 20] [--generations 1] [--seed 9] [--config FILE] [--out DIR]
# Prints one line per kill and a summary; exit status 1 when any trials.csv differs.
set -euo pipefail
cd "$(dirname "$0")/.."
kills=20 generations=1 seed=9 config=config/session.toml out=""
while [ $# -gt 0 ]; do
    case "$1" in
    --kills) kills="$2"; shift 2 ;;
    --generations) generations="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "kill_resume.sh: unknown argument $1" >&2; exit 2 ;;
    esac
done
gaitlab="${GAITLAB:-build/host/bin/gaitlab}"
[ -x "$gaitlab" ] || { echo "kill_resume.sh: $gaitlab not built (cmake --build build/host --target gaitlab)" >&2; exit 2; }
out="${out:-$(mktemp -d /tmp/gaitlab-kill-resume.XXXXXX)}"
mkdir -p "$out"
train=("$gaitlab" train --robot sim --camera sim --config "$config" --seed "$seed" --generations "$generations" --no-report)

t0=$(date +%s.%N)
"${train[@]}" --out "$out/whole" >"$out/whole.log" 2>&1
t1=$(date +%s.%N)
whole_s=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
echo "uninterrupted: $(grep -c '' "$out/whole/trials.csv") lines in trials.csv, ${whole_s} s wall"

RANDOM=$seed
same=0
for i in $(seq 1 "$kills"); do
    dir="$out/kill$i"
    # A moment in (2 %, 98 %) of the uninterrupted run's wall time.
    at=$(awk -v w="$whole_s" -v r="$RANDOM" 'BEGIN { printf "%.2f", w * (2 + r % 96) / 100 }')
    "${train[@]}" --out "$dir" >"$dir.log" 2>&1 &
    pid=$!
    sleep "$at"
    killed=no
    if kill -0 "$pid" 2>/dev/null; then
        kill -KILL "$pid"
        killed=yes
    fi
    wait "$pid" 2>/dev/null || true
    journaled=$(grep -c 'trials [0-9]*/' "$dir.log" || true)
    if [ "$killed" = yes ] && [ -f "$dir/journal.sqlite" ]; then
        "$gaitlab" train --resume "$dir" --no-report >"$dir.resume.log" 2>&1 || true
    elif [ "$killed" = yes ]; then
        killed="yes, before its journal existed: started again"
        "${train[@]}" --out "$dir" >"$dir.resume.log" 2>&1 || true
    fi
    if cmp -s "$out/whole/trials.csv" "$dir/trials.csv"; then
        same=$((same + 1))
        verdict=identical
    else
        verdict=DIFFERS
    fi
    echo "kill $i: at ${at} s (killed: $killed, $journaled trials done), resumed: $verdict"
done
echo "kill/resume: $same of $kills resumed sessions give the uninterrupted run's trials.csv ($out)"
[ "$same" -eq "$kills" ]
