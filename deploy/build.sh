#!/usr/bin/env bash
# Set-up, build, and then run or test: what the README's two commands call.
#   deploy/build.sh run [deixis run options]   installs, builds, runs profiles/sim.yaml
#   deploy/build.sh test                        installs, builds, runs every test (ctest)
#   deploy/build.sh build                       installs and builds only
set -euo pipefail
cd "$(dirname "$0")/.."
what="${1:-build}"
shift || true
bash deploy/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
# The main job needs only the deixis program; the tests and benchmarks are built for `test` and
# `build` (a bare machine: about 2 minutes instead of 5 after the packages).
if [ "$what" = run ]; then cmake --build build -j "$(nproc)" --target deixis
else cmake --build build -j "$(nproc)"; fi
case "$what" in
  run) exec build/deploy/deixis run profiles/sim.yaml "$@" ;;
  test) cd build && exec ctest --output-on-failure -j "$(nproc)" "$@" ;;
  build) ;;
  *) echo "usage: deploy/build.sh run|test|build" >&2; exit 2 ;;
esac
