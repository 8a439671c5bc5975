#!/usr/bin/env bash
# Installs every build and run-time dependency of deixis from Debian 12's packages, and the two
# npm packages the capture tests use (@mcap/core, an independent MCAP reader; @foxglove/schemas,
# Foxglove's visualization schemas) into build/node.
# Idempotent: what is already present is skipped; safe to run on every build.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config procps
  libeigen3-dev libpcl-dev
  cyclonedds-dev cyclonedds-tools libiceoryx-posh-dev iceoryx iproute2
  libddsc0debian openssl  # DDS Security: its plugins, and `deixis keys` signs with the openssl command
  libflatbuffers-dev flatbuffers-compiler
  libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev libtiff-dev
  espeak-ng libespeak-ng-dev pocketsphinx libpocketsphinx-dev pocketsphinx-en-us
  libpulse-dev pulseaudio pulseaudio-utils  # the microphone; its test starts a sound server
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev  # the fuzz targets (libFuzzer) and their sanitizers: tests/fuzz
  clang-format  # tests/layout/check_format.sh (format_test)
)

# Node.js from Debian unless the machine has one already.
command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" </dev/null
fi

node_dir="$(cd "$(dirname "$0")/.." && pwd)/build/node"
npm_packages=(@mcap/core@2.2.2 @foxglove/schemas@2.1.0)
if [ -f "$node_dir/node_modules/@mcap/core/package.json" ] && [ -f "$node_dir/node_modules/@foxglove/schemas/package.json" ]; then
  echo "install-deps: npm packages present in $node_dir"
else
  mkdir -p "$node_dir"
  if npm install --prefix "$node_dir" --no-audit --no-fund --loglevel=error "${npm_packages[@]}" </dev/null; then
    echo "install-deps: installed ${npm_packages[*]} into $node_dir"
  else
    echo "install-deps: npm install failed: the capture tests that need @mcap/core will report themselves skipped"
  fi
fi
