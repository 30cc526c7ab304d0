#!/usr/bin/env bash
# The README's main job: install what is missing, build the server and the
# CLI, start relayplan-server on a free loopback port, wait until it reports
# SERVING, run DESIGN.md's default scenario through it with relayctl
# (embedded office map, BS centre, 200 random goals with seed 1, 20 robots,
# strategy auto), print the summary, stop the server (SIGTERM, graceful
# drain) and exit with relayctl's exit code.
#
# Usage: bash docker/demo.sh [extra relayctl plan flags, e.g. --json]
# Environment: RELAYPLAN_BUILD_DIR (default: build).
# Works on a fresh Debian 12 as root (install-deps.sh uses apt-get).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="${RELAYPLAN_BUILD_DIR:-build}"

bash docker/install-deps.sh build

export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"   # cache hits across checkouts
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"

cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" --target relayplan-server relayctl

server_bin="$build_dir/server/relayplan-server"
relayctl_bin="$build_dir/client/relayctl"

work_dir="$(mktemp -d /tmp/relayplan-demo.XXXXXX)"
server_pid=""
cleanup() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" 2>/dev/null || true
    for _ in $(seq 1 100); do
      kill -0 "$server_pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -KILL "$server_pid" 2>/dev/null || true
  fi
  rm -rf "$work_dir"
}
trap cleanup EXIT INT TERM

# Port 0: the server binds a free port and writes it to the port file.
"$server_bin" --listen 127.0.0.1:0 --port_file "$work_dir/port" 2>"$work_dir/server.log" &
server_pid=$!

port=""
for _ in $(seq 1 200); do
  if [ -s "$work_dir/port" ]; then
    port="$(cat "$work_dir/port")"
    break
  fi
  if ! kill -0 "$server_pid" 2>/dev/null; then
    echo "demo: relayplan-server exited early:" >&2
    cat "$work_dir/server.log" >&2
    exit 1
  fi
  sleep 0.1
done
if [ -z "$port" ]; then
  echo "demo: relayplan-server did not report its port within 20 s" >&2
  exit 1
fi
address="127.0.0.1:$port"

serving=0
for _ in $(seq 1 60); do
  if "$relayctl_bin" health --server "$address" --timeout-s 2 >/dev/null 2>&1; then
    serving=1
    break
  fi
  sleep 0.5
done
if [ "$serving" -ne 1 ]; then
  echo "demo: relayplan-server at $address never reported SERVING" >&2
  cat "$work_dir/server.log" >&2
  exit 1
fi
echo "demo: relayplan-server (pid $server_pid) is SERVING on $address"
echo "demo: relayctl plan --server $address --default-map --bs centre --random-goals 200 --seed 1 --robots 20 --strategy auto"

set +e
"$relayctl_bin" plan --server "$address" --default-map --bs centre --random-goals 200 --seed 1 --robots 20 \
  --strategy auto "$@"
status=$?
set -e

kill -TERM "$server_pid"
if wait "$server_pid"; then
  echo "demo: relayplan-server stopped"
else
  echo "demo: relayplan-server exited with code $?" >&2
fi
server_pid=""
exit "$status"
