#!/usr/bin/env bash
# Installs every build and run-time dependency of deixis from Debian 12's packages.
# Idempotent: packages already present are skipped by apt-get; safe to run on every build.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libpcl-dev
  cyclonedds-dev cyclonedds-tools libiceoryx-posh-dev iceoryx iproute2
  libflatbuffers-dev flatbuffers-compiler
  libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev libtiff-dev
  espeak-ng libespeak-ng-dev pocketsphinx libpocketsphinx-dev pocketsphinx-en-us
  libgtest-dev libgmock-dev libbenchmark-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" </dev/null
