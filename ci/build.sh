#!/usr/bin/env bash
# ci/build.sh NAME [cmake args...]: configures and builds build/NAME with Ninja.
# Shared by ci/main.sh and ci/test.sh so both build the same way.
set -euo pipefail
cd "$(dirname "$0")/.."
name=$1
shift
cmake -G Ninja -S . -B "build/$name" "$@" > "build/$name.configure.log" 2>&1 ||
  { cat "build/$name.configure.log"; exit 1; }
ninja -C "build/$name"
