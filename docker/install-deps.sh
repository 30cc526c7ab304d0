#!/usr/bin/env bash
# Installs the Debian 12 packages relayplan needs to build, test and run.
# Idempotent: when every package is already installed it exits within a second
# without touching apt. Usage: docker/install-deps.sh [build|runtime|test]
#   build   (default) compilers, libraries and headers to build everything
#   test    build + the tools the test suite drives (python grpc client, ccache,
#           clang + libFuzzer for tests/fuzz,
#           nginx for the map-affinity test of deploy/, matplotlib for the
#           evaluation plots of tests/eval/plot.py, pip/setuptools/pytest
#           for the Python client package, pypng, curl for the HTTP examples,
#           chromium for the plan viewer's headless test, mosquitto + node/npm
#           for the VDA 5050 end-to-end test of tests/vda5050)
#   runtime the shared libraries the server binary needs (used by the container)
set -euo pipefail

profile="${1:-build}"

build_packages=(
  g++ cmake ninja-build pkg-config ccache git ca-certificates
  libgrpc++-dev protobuf-compiler-grpc protobuf-compiler libprotobuf-dev grpc-proto
  libabsl-dev libeigen3-dev libspdlog-dev libfmt-dev prometheus-cpp-dev
  libyaml-cpp-dev libpng-dev libssl-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  golang-github-gogo-googleapis-dev
  libcli11-dev
  libmosquitto-dev
  nlohmann-json3-dev
)
test_packages=(
  python3 python3-grpcio python3-grpc-tools python3-protobuf openssl procps
  nginx clang libclang-rt-14-dev python3-matplotlib
  python3-pip python3-setuptools python3-pytest python3-png curl chromium
  mosquitto nodejs
)
# relayplan-dispatch's end-to-end test runs virtual VDA 5050 vehicles on node
# (tests/vda5050/e2e, npm ci). Debian's npm only when no npm is present, so a
# nodejs that bundles its own npm (e.g. from NodeSource) is left alone.
if ! command -v npm >/dev/null 2>&1; then
  test_packages+=(npm)
fi
runtime_packages=(
  libgrpc++1.51 libprotobuf32 libprometheus-cpp-pull1.0 libprometheus-cpp-core1.0
  libspdlog1.10 libyaml-cpp0.7 libpng16-16 libssl3 ca-certificates
)

case "$profile" in
  build) wanted=("${build_packages[@]}") ;;
  test) wanted=("${build_packages[@]}" "${test_packages[@]}") ;;
  runtime) wanted=("${runtime_packages[@]}") ;;
  *) echo "usage: $0 [build|test|runtime]" >&2; exit 2 ;;
esac

missing=()
for package in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
else
  sudo_cmd=()
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
