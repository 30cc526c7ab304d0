#!/usr/bin/env bash
# The installed package as an integrator sees it (ctest: install_consumers):
#   cmake --install BUILD_DIR --prefix WORK/prefix, then builds
#   core_consumer   find_package(relayplan COMPONENTS core) with protobuf, gRPC
#                   and prometheus made unfindable; the binary links none of them
#   client_consumer find_package(relayplan COMPONENTS client)
# and checks what they print: the office map's digest equals relayctl's, the
# small grid's digest is the same through core and through relayplan::proto,
# and the client library reaches a real relayplan-server on a loopback port
# (SERVING) and reports a closed port as UNAVAILABLE.
# usage: check.sh BUILD_DIR RELAYCTL SERVER_BINARY WORK_DIR
set -euo pipefail
build_dir=$1 relayctl=$2 server_binary=$3 work=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix

fail() { echo "check.sh: $*" >&2; exit 1; }

cmake --install "$build_dir" --prefix "$prefix" > "$work/install.log"
for file in lib/cmake/relayplan/relayplanConfig.cmake lib/cmake/relayplan/relayplan-core-targets.cmake \
            lib/cmake/relayplan/relayplan-shared-targets.cmake \
            lib/cmake/relayplan/relayplan-client-targets.cmake include/core/grid/occupancy_grid.h \
            include/client/deployment_planner_client.h include/relayplan/v1/grid.pb.h; do
  [ -f "$prefix/$file" ] || fail "not installed: $file"
done

cmake -S "$here/core_consumer" -B "$work/core-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  --no-warn-unused-cli -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_DISABLE_FIND_PACKAGE_gRPC=ON -DCMAKE_DISABLE_FIND_PACKAGE_Protobuf=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_prometheus-cpp=ON > "$work/core-configure.log" || { cat "$work/core-configure.log"; fail "core consumer: configure failed"; }
cmake --build "$work/core-build" > "$work/core-build.log" || { cat "$work/core-build.log"; fail "core consumer: build failed"; }
if ldd "$work/core-build/core_consumer" | grep -E "grpc|protobuf|prometheus"; then
  fail "core_consumer links gRPC, protobuf or prometheus"
fi
core_out=$("$work/core-build/core_consumer")

cmake -S "$here/client_consumer" -B "$work/client-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$work/client-configure.log" || { cat "$work/client-configure.log"; fail "client consumer: configure failed"; }
cmake --build "$work/client-build" > "$work/client-build.log" || { cat "$work/client-build.log"; fail "client consumer: build failed"; }

office_digest=$("$relayctl" map info --default-map --json | sed -n 's/.*"digest": "\([0-9a-f]*\)".*/\1/p')
[ ${#office_digest} -eq 64 ] || fail "relayctl printed no digest"
expected_core="office 229 x 328 digest $office_digest"
[ "$(echo "$core_out" | sed -n 1p)" = "$expected_core" ] || fail "core_consumer: '$core_out', expected '$expected_core'"
small_core=$(echo "$core_out" | sed -n 2p)
[[ $small_core =~ ^small\ digest\ [0-9a-f]{64}$ ]] || fail "core_consumer: '$small_core'"

"$server_binary" --listen 127.0.0.1:0 > "$work/server.log" 2>&1 &
server_pid=$!
trap 'kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true' EXIT
port=
for _ in $(seq 1 100); do
  port=$(sed -n 's/.* port=\([0-9]*\) .*/\1/p' "$work/server.log" | head -1)
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { cat "$work/server.log"; fail "the server did not start"; }

client_out=$("$work/client-build/client_consumer" "127.0.0.1:$port")
expected_client="$small_core
health SERVING"
[ "$client_out" = "$expected_client" ] || fail "client_consumer: '$client_out', expected '$expected_client'"
closed_out=$("$work/client-build/client_consumer" 127.0.0.1:1 | sed -n 2p)
[ "$closed_out" = "health UNAVAILABLE" ] || fail "client_consumer on a closed port: '$closed_out'"
echo "install consumers: core and client built against $prefix; outputs as expected"
