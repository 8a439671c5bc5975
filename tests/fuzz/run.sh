#!/usr/bin/env bash
# Runs every fuzz target (or those named) for SECONDS each on its corpus, seeded from real files:
# a capture made now (every message type as received, the invocation logs, the capture itself),
# the shipped profiles, scenarios and gesture parameters, WAVs spoken by espeak-ng, and the heads
# of the recordings, clouds and depth images in ../shared/data (never copied into the project: the
# corpus lives in the build folder). The inputs in tests/fuzz/regressions/<target>/ (what the
# fuzzers once found) run first, every time.
# Usage: tests/fuzz/run.sh BUILD_DIR SECONDS [TARGET...]
#   BUILD_DIR is a DEIXIS_FUZZ=ON build (see CMakeLists.txt); exit 1 on any crash, leak or UB.
set -u
build="$1"; seconds="$2"; shift 2
src="$(cd "$(dirname "$0")/../.." && pwd)"
data="$src/../shared/data"
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_message fuzz_envelope fuzz_invocations fuzz_mcap fuzz_profile fuzz_files)
corpus="$build/fuzz-corpus"; artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"

seed() {  # the seed corpus of each target, made once per build folder
  [ -f "$corpus/.made" ] && return
  rm -rf "$corpus"; mkdir -p "$corpus"/{message,envelope,invocations,mcap,profile,files}
  local deixis="$src/build/deploy/deixis" cap="$corpus/seed.mcap"
  if [ -x "$deixis" ] && [ -d "$data/hr2i_extras" ]; then
    "$deixis" record "$src/tests/replay/sim_short.yaml" --fast --duration 12 --out "$cap" >/dev/null 2>&1 || cp "$src/tests/replay/sim_short.mcap" "$cap"
  else
    cp "$src/tests/replay/sim_short.mcap" "$cap"
  fi
  "$build/tests/fuzz/fuzz_corpus" "$cap" "$corpus" || exit 1
  cp "$src"/profiles/*.yaml "$src"/tests/fixtures/*.yaml "$src"/tests/replay/*.yaml "$corpus/profile/" 2>/dev/null
  # fuzz_files: the first byte picks the reader (see fuzz_files.cc); each seed is at most 64 KiB.
  local n=0
  put() {  # $1: reader byte, $2: file
    n=$((n + 1)); { printf "\\x$(printf %02x "$1")"; head -c 65536 "$2"; } >"$corpus/files/seed$n"
  }
  for f in "$src"/profiles/scenarios/*.yaml; do put 0 "$f"; done
  for f in "$src"/profiles/gestures/*.yaml; do put 1 "$f"; done
  if command -v espeak-ng >/dev/null; then
    for w in yes no; do espeak-ng -w "$corpus/$w.wav" "$w" 2>/dev/null && put 2 "$corpus/$w.wav"; done
  fi
  for f in $(ls "$data"/mosd_tabletop/*.pcd "$data"/pcl_floor_scenes/*.pcd 2>/dev/null | head -4); do put 3 "$f"; done
  for f in $(find "$data/pcl_floor_scenes" -name '*.tiff' 2>/dev/null | head -2); do put 4 "$f"; done
  for f in $(ls "$data"/hr2i_hupba/HuPBA_seqs1[01].csv 2>/dev/null); do put 5 "$f"; done
  for f in $(ls "$data"/hr2i_hupba/GT/*.csv 2>/dev/null | head -3); do put 6 "$f"; done
  for f in $(ls "$data"/utkinect_action3d/joints_*.txt 2>/dev/null | head -3); do put 7 "$f"; done
  for f in $(ls "$data"/msr_action3d/*_skeleton3D.txt 2>/dev/null | head -3); do put 8 "$f"; done
  put 9 "$src/profiles/scenarios/population.yaml"
  touch "$corpus/.made"
}
seed

fail=0
printf '%-18s %12s %10s %8s %s\n' target executions exec/s corpus result
for t in "${targets[@]}"; do
  bin="$build/tests/fuzz/$t"
  [ -x "$bin" ] || { echo "$t: not built ($bin)"; fail=1; continue; }
  dir="$corpus/${t#fuzz_}"; reg="$src/tests/fuzz/regressions/$t"
  mkdir -p "$dir" "$artifacts/$t"
  dirs=("$dir"); [ -d "$reg" ] && dirs+=("$reg")
  log="$artifacts/$t.log"
  # Leaks count (detect_leaks), as do UB reports (built with -fno-sanitize-recover).
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$bin" -max_total_time="$seconds" -max_len=65536 -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$artifacts/$t/" "${dirs[@]}" >"$log" 2>&1 </dev/null
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$')
  size=$(ls "$dir" | wc -l)
  if [ $rc -eq 0 ]; then res=ok; else res="FAILED (exit $rc): $(ls "$artifacts/$t" | head -3 | tr '\n' ' ') see $log"; fail=1; fi
  printf '%-18s %12s %10s %8s %s\n' "$t" "${execs:-?}" "${rate:-?}" "$size" "$res"
done
exit $fail
