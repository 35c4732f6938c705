#!/usr/bin/env bash
# libFuzzer over the scene, sweep and --set parsers (tests/fuzz/): configures a clang build with
# the fuzzer, AddressSanitizer and UBSan (build-fuzz), builds only the fuzz targets and what they
# link, and runs each for a bounded time from its committed seed corpus. Exits non-zero on any
# finding (a crash, an exception other than SceneError, a sanitizer report, a leak, a timeout);
# the input that found it is left in $build/findings/<target>/.
#   ZEROG_FUZZ_SECONDS    seconds per target (default 60)
#   ZEROG_FUZZ_BUILD_DIR  build folder (default build-fuzz)
#   ZEROG_FUZZ_TARGETS    which targets (default "scene_fuzz sweep_fuzz set_fuzz")
set -euo pipefail
cd "$(dirname "$0")/.."
build="${ZEROG_FUZZ_BUILD_DIR:-build-fuzz}"
seconds="${ZEROG_FUZZ_SECONDS:-60}"
targets="${ZEROG_FUZZ_TARGETS:-scene_fuzz sweep_fuzz set_fuzz}"
scripts/install-deps.sh
# -O1 with assertions on: the usual fuzzing trade of speed for checks.
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DZEROG_FUZZ=ON -DZEROG_WERROR=ON \
  -DZEROG_BUILD_TESTS=OFF -DZEROG_BUILD_BENCH=OFF -DZEROG_MPI=OFF
# shellcheck disable=SC2086
cmake --build "$build" -j2 --target $targets

status=0
for t in $targets; do
  name="${t%_fuzz}"
  work="$build/corpus/$name"      # grows as the fuzzer finds new inputs; the seeds stay as committed
  findings="$build/findings/$name"
  mkdir -p "$work" "$findings"
  echo "fuzz: $t for ${seconds} s"
  if ! "$build/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len=8192 \
    -dict=tests/fuzz/yaml.dict -artifact_prefix="$findings/" -print_final_stats=1 \
    "$work" "tests/fuzz/corpus/$name" 2>"$build/$t.log"; then
    echo "fuzz: $t: FINDING (inputs in $findings/)"
    grep -E "ERROR|SUMMARY|finding|uncaught|terminate" "$build/$t.log" | head -20 || true
    status=1
  fi
  # The last status line: executions, exec/s, coverage (cov: edges, ft: features).
  grep -E "^#[0-9]+" "$build/$t.log" | tail -1 || true
  grep -E "stat::(number_of_executed_units|average_exec_per_sec)" "$build/$t.log" || true
done
exit $status
