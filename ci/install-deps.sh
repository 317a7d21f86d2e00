#!/usr/bin/env bash
# Installs what adit needs from Debian 12's packages, only what is missing (idempotent).
# Runs as root (CI and the developer machines are root); elsewhere it uses sudo.
# docs/dependencies.md says why each package is there.
set -euo pipefail

packages=(
  cmake ninja-build g++ clang libclang-rt-14-dev   # build, clang++ build, libFuzzer
  libeigen3-dev libsuitesparse-dev                  # linear algebra, CHOLMOD
  catch2 libbenchmark-dev                           # tests, benchmarks
  libyaml-cpp-dev libcli11-dev                      # params/scenario YAML, command line
  zlib1g-dev libbz2-dev libpng-dev                  # .log.gz, bag chunks, PNG
  librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev  # ROS 1 bags
  libosmesa6-dev                                    # off-screen 3-D pictures
  libssl-dev                                        # SHA-256 of the report's products
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
