#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan, build-fuzz/) and runs
# each for a bounded time on a scratch copy of its corpus in
# tests/fuzz/corpus/<target>. A crash, an error code the target does not
# allow, an input that runs longer than 10 s, an RSS above 1 GiB or a single
# allocation above 256 MiB (what a PNG bomb would ask for) fails the run; the
# failing input is left in build-fuzz/findings/.
#   tests/fuzz/run.sh [SECONDS_PER_TARGET]      default 45
#   RELAYPLAN_FUZZ_TARGETS="image ros_yaml" tests/fuzz/run.sh 10
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$top"
seconds="${1:-45}"
targets="${RELAYPLAN_FUZZ_TARGETS:-ros_yaml image movingai request}"

bash docker/install-deps.sh test
build_dir="${RELAYPLAN_FUZZ_BUILD_DIR:-build-fuzz}"
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRELAYPLAN_FUZZ=ON -DRELAYPLAN_BUILD_TESTS=OFF -DRELAYPLAN_BUILD_BENCHMARKS=OFF >/dev/null
fuzzers=()
for target in $targets; do fuzzers+=("fuzz_$target"); done
ninja -C "$build_dir" -j "$(nproc)" "${fuzzers[@]}" fuzz_request_seeds
# The request seeds are written by fuzz_request_seeds (valid requests of each
# RPC on a small hand-built map) when the corpus holds none yet.
if [ -z "$(ls -A tests/fuzz/corpus/request 2>/dev/null)" ]; then
  mkdir -p tests/fuzz/corpus/request
  "$build_dir/tests/fuzz/fuzz_request_seeds" tests/fuzz/corpus/request
fi

findings="$build_dir/findings"
mkdir -p "$findings"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for target in $targets; do
  scratch="$(mktemp -d)"
  case "$target" in
    request) max_len=16384 ;;
    image) max_len=8192 ;;
    *) max_len=4096 ;;
  esac
  echo "fuzz: $target for $seconds s"
  if ! "$build_dir/tests/fuzz/fuzz_$target" "$scratch" "tests/fuzz/corpus/$target" \
      -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=1024 -malloc_limit_mb=256 \
      -artifact_prefix="$findings/$target-" -print_final_stats=1 >"$findings/$target.log" 2>&1; then
    echo "fuzz: $target FAILED; see $findings/$target.log" >&2
    tail -40 "$findings/$target.log" >&2
    status=1
  else
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$findings/$target.log" | tr '\n' ' '
    echo
  fi
  rm -rf "$scratch"
done
exit "$status"
