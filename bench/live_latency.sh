#!/usr/bin/env bash
# The live path's latencies, each measured by the run's end-to-end deadline on real processes:
# a tracker's frame published through the bridge -> skeleton features (live_bridge_*, over UDP on
# loopback), the end of a voice in the microphone -> its Answer (live_microphone, PulseAudio), and
# an odometry cut -> zero twist at the base (live_ros2_dropout). Prints the figures.
# Usage: bench/live_latency.sh [BUILD_DIR]   (after a build; each test skips itself without its tools)
set -euo pipefail
build="${1:-build}"
cd "$build"
ctest -R "live_bridge|live_microphone|live_ros2_dropout" -V 2>&1 |
  grep -E "feed -> features|end of voice -> Answer|odometry drop-out|SKIPPED|FAILED" |
  sed -E 's/^[0-9]+: //'
