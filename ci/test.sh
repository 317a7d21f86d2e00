#!/usr/bin/env bash
# The README's test command (and all that .ci/run does): installs what is missing, then
#  1. builds with g++ (Release), clang++ (Release) and g++ (Debug, -Og), and runs every test
#     in each; the golden tests of all three compare against the same files in golden/,
#     so a pass means all three builds write the same bytes (docs/determinism.md);
#  2. builds the libFuzzer targets with clang++ and runs each for ADIT_FUZZ_SECONDS
#     (default 30); any finding fails the run.
# Ends with one line "total: N passed, M failed".
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/install-deps.sh
mkdir -p build

passed=0
failed=0
run_ctest() {
  local name=$1
  echo "== ctest build/$name"
  local log="build/$name.ctest.log"
  set +e
  ctest --test-dir "build/$name" --output-on-failure -j2 2>&1 | tee "$log"
  set -e
  local line
  line=$(grep -E 'tests passed, [0-9]+ tests failed out of [0-9]+' "$log" | tail -n 1 || true)
  if [ -z "$line" ]; then
    echo "ci: no test summary from build/$name"
    failed=$((failed + 1))
    return
  fi
  local nfail ntotal
  nfail=$(echo "$line" | sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\1/')
  ntotal=$(echo "$line" | sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\2/')
  passed=$((passed + ntotal - nfail))
  failed=$((failed + nfail))
}

echo "== build gcc-release"
CXX=g++ bash ci/build.sh gcc-release -DCMAKE_BUILD_TYPE=Release
run_ctest gcc-release
echo "== build clang-release"
CXX=clang++ bash ci/build.sh clang-release -DCMAKE_BUILD_TYPE=Release -DADIT_BENCH=OFF
run_ctest clang-release
echo "== build gcc-debug"
# Debug at -Og, not CMake's default -O0: asserts and debug info stay, the code generation still
# differs from the Release builds (what the golden comparison is for), and the Eigen-heavy tests
# run 5-10x faster (one vertical-SLAM test took 980 s at -O0, which CI's 90 minutes cannot afford).
CXX=g++ bash ci/build.sh gcc-debug -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-Og -g" -DADIT_BENCH=OFF
run_ctest gcc-debug

echo "== fuzz"
CXX=clang++ bash ci/build.sh fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DADIT_FUZZ=ON \
  -DADIT_TESTS=OFF -DADIT_BENCH=OFF
seconds=${ADIT_FUZZ_SECONDS:-30}
for target in build/fuzz/fuzz/*_fuzz; do
  name=$(basename "$target" _fuzz)
  work="build/fuzz/corpus-$name"
  rm -rf "$work" && mkdir -p "$work" build/fuzz/artifacts
  [ -d "fuzz/corpus/$name" ] && cp -r "fuzz/corpus/$name/." "$work/"
  echo "== fuzz $name for ${seconds}s"
  if "$target" -max_total_time="$seconds" -print_final_stats=0 -artifact_prefix="build/fuzz/artifacts/$name-" \
      "$work" > "build/fuzz/$name.log" 2>&1; then
    passed=$((passed + 1))
    tail -n 1 "build/fuzz/$name.log"
  else
    failed=$((failed + 1))
    tail -n 40 "build/fuzz/$name.log"
    echo "ci: fuzz target $name found a problem; reproduce with: $target build/fuzz/artifacts/$name-*"
  fi
done

echo "total: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
