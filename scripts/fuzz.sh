#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build/fuzz and runs each for a while.
# usage: scripts/fuzz.sh [seconds per target, default 60]
# Corpora live in build/fuzz/corpus/<target> (seeded with valid frames, kept between runs);
# crash reproducers go to build/fuzz/crashes/. Exit status 1 when any target found a crash.
# GAITLAB_FUZZ_SKIP overrides the areas left out of this build (default: everything host-side,
# which the fuzz targets do not need).
set -euo pipefail

secs="${1:-60}"
if ! [[ "$secs" =~ ^[0-9]+$ ]] || [ "$secs" -lt 1 ]; then
  echo "fuzz.sh: seconds must be a positive integer, got '$secs'" >&2
  exit 2
fi
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build/fuzz"
skip="${GAITLAB_FUZZ_SKIP:-host;hil;bench;tests}"

CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DGAITLAB_FUZZ=ON \
  -DGAITLAB_SKIP="$skip" >"$build.configure.log" 2>&1 || {
  cat "$build.configure.log" >&2
  echo "fuzz.sh: configure failed (log above)" >&2
  exit 1
}

mapfile -t targets < <(grep -v '^$' "$build/fuzz/fuzz_targets.txt")
if [ "${#targets[@]}" -eq 0 ]; then
  echo "fuzz.sh: no fuzz targets configured" >&2
  exit 1
fi
cmake --build "$build" -j2 --target fuzz_corpus_gen "${targets[@]}"

seeds="$build/corpus/_seeds"
mkdir -p "$seeds" "$build/crashes"
"$build/fuzz/fuzz_corpus_gen" "$seeds"

found=0
summary=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  mkdir -p "$corpus"
  cp -n "$seeds"/* "$corpus"/ 2>/dev/null || true
  log="$build/$t.log"
  echo "== $t: ${secs}s, corpus $corpus"
  rc=0
  "$build/fuzz/$t" -max_total_time="$secs" -print_final_stats=1 -timeout=10 -rss_limit_mb=1024 \
    -artifact_prefix="$build/crashes/$t-" "$corpus" >"$log" 2>&1 || rc=$?
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')"
  rate="$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')"
  cov="$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)"
  files="$(ls "$corpus" | wc -l)"
  crashes="$(ls "$build/crashes/" 2>/dev/null | grep "^$t-" || true)"
  line="$t: $execs executions ($rate/s), ${cov:-cov: ?}, corpus $files files, exit $rc"
  if [ -n "$crashes" ] || [ "$rc" -ne 0 ]; then
    found=1
    line="$line, FINDINGS: ${crashes:-see $log}"
    tail -40 "$log" >&2
  else
    line="$line, no crashes"
  fi
  summary+=("$line")
done

echo "== summary"
printf '%s\n' "${summary[@]}"
exit "$found"
