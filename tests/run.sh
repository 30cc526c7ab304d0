#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every test
# through ctest (unit, integration, and each benchmark once as a smoke run).
#   tests/run.sh              normal build in build/
#   tests/run.sh --sanitize   ASan+UBSan build of the tests in build-asan/
#                             (benchmarks left out)
#   tests/run.sh --tsan       ThreadSanitizer build of the unit and integration
#                             tests in build-tsan/ (benchmarks left out;
#                             suppressions for uninstrumented libraries in
#                             tests/tsan.supp)
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$top"

sanitize=0
tsan=0
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1 ;;
    --tsan) tsan=1 ;;
    *) echo "usage: $0 [--sanitize | --tsan]" >&2; exit 2 ;;
  esac
done

bash docker/install-deps.sh test

# ccache keys on paths relative to the checkout, so a fresh clone in another
# folder (CI) reuses what earlier builds of the same sources compiled.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$top}"
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"

jobs="$(nproc)"
# A sanitizer build of the tests (benchmarks left out) in $1 with CMake
# option $2, run with the environment the caller exported; further arguments
# go to ctest.
sanitized_suite() {
  local build_dir="${RELAYPLAN_BUILD_DIR:-$1}"
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -D"$2"=ON -DRELAYPLAN_BUILD_BENCHMARKS=OFF >/dev/null
  ninja -C "$build_dir" -j "$jobs"
  ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" --label-exclude benchmark "${@:3}"
}
if [ "$tsan" -eq 1 ]; then
  # ignore_noninstrumented_modules: memcpy, memmove and the like called from
  # inside a Debian library (built without TSan) are ordered by that
  # library's own locks, which TSan cannot see; tests/tsan.supp has the rest.
  # suppress_equal_addresses=0: TSan's de-duplication by address searches a
  # list of every racy address seen so far, once per racy access. The HTTP
  # gateway parses a plan's response (~10^5 doubles) that the service wrote
  # on another thread of the in-process channel (a suppressed hand-over,
  # grpc::SerializationTraits in tests/tsan.supp): with the search, one
  # 200-goal planDeployment over HTTP outran the tests' 120 s HTTP timeout;
  # without it, 7.8 s. Reports are not lost (halt_on_error stops at the
  # first one anyway).
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1:suppress_equal_addresses=0:suppressions=$top/tests/tsan.supp"
  # Every suite runs but examples_test (the ones that plan whole missions do
  # less under TSan: tests/testing/sanitizers.h). examples_test runs the
  # shipped examples as they are: their own 60 s deadlines are shorter than
  # AUTO on their 200 goals against a TSan server (DEADLINE_EXCEEDED, not a
  # race; the release and ASan legs run it). RELAYPLAN_TSAN_EXCLUDE="" runs
  # it too, RELAYPLAN_TSAN_EXCLUDE="regex" leaves others out.
  tsan_exclude="${RELAYPLAN_TSAN_EXCLUDE-^examples_test$}"
  if [ -n "$tsan_exclude" ]; then
    sanitized_suite build-tsan RELAYPLAN_TSAN -E "$tsan_exclude"
  else
    sanitized_suite build-tsan RELAYPLAN_TSAN
  fi
elif [ "$sanitize" -eq 1 ]; then
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  sanitized_suite build-asan RELAYPLAN_SANITIZE
else
  build_dir="${RELAYPLAN_BUILD_DIR:-build}"
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  ninja -C "$build_dir" -j "$jobs"
  ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
fi
